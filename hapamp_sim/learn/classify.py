"""`hapamp classify`: can the surface be told apart from what the master measures? (issue 17)

Dataset (`load_dataset`): one row per ok case of a batch folder's results.csv; the label is any column
(`name` by default); the features are learn.features' band powers, rms and kurtosis of x_m_enc and f_m over
each case's steady window (its signals.npz, master-side signals only; a case whose features cannot be computed,
e.g. a window shorter than a Welch segment, is skipped and counted with a note), plus the felt-profile ISO parameters
(`felt.iso.*` columns) where the batch has them for every case (skipped, with a note, where not). Failed
cases are skipped and counted. The group of a case is its seed: the values of the swept keys named `seed`
or `*.seed` (e.g. `seed`, `surface.roughness.seed`), joined; `--group KEY` names another column.

Model and validation (`cross_validate`): standardisation + multinomial logistic regression (L2, C = 1;
scikit-learn's LogisticRegression), a linear model whose standardised coefficients say which features carry
the decision. Stratified k-fold cross-validation grouped by seed (sklearn StratifiedGroupKFold, shuffled with a
fixed random_state): no seed is in both a fold's training and test cases (checked on every split, not assumed).
Reported: accuracy (pooled over the folds' test predictions; every case is predicted once), accuracy_std (the
standard deviation of the per-fold accuracies), chance_level (the largest class's share: what always guessing
it scores), a permutation test's p-value (sklearn permutation_test_score with the same folds and groups:
labels permuted within each seed group, so the null keeps the group structure; p = (1 + #{permuted score >=
score}) / (1 + n_permutations), Ojala & Garriga, JMLR 11, 2010), the confusion matrix (rows true, columns
predicted, counts), the hardest pairs (the pairs of classes most often confused: (C_ij + C_ji) / (n_i + n_j)),
and the features by importance (the mean over folds and classes of |coefficient| on standardised features).

With `by` keys (`--by KEY`, up to two) the dataset is also classified separately for each combination of
their values (e.g. noise level x position scale): `by` in classify.json lists each subset's result (a subset
that cannot be cross-validated, e.g. too few seeds left by failed cases, has null numbers and its `reason`), and
`parting` gives, per value of the first key, whether the accuracies of the second key's values differ by more
than twice the standard error of their difference (per-fold spreads over sqrt(k)), and the first such value.

Needs scikit-learn (the `learn` extra): imported inside the functions that use it.
"""
from __future__ import annotations

import csv
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from ..errors import HapampError
from . import features as feat

#: Felt-profile ISO parameters read from results.csv when present (i13-felt's summary keys).
FELT_PREFIX = "felt.iso."
DEFAULT_FOLDS = 4
DEFAULT_PERMUTATIONS = 200
RANDOM_STATE = 0
HARDEST = 5     #: hardest pairs listed
TOP_FEATURES = 10


class ClassifyError(HapampError):
    """Bad input to `hapamp classify` (not a batch folder, an unknown column, too few cases): exit 2."""


@dataclass
class Dataset:
    """X (cases x features), y (labels, str), groups (seed group, str), the feature names, the case ids,
    extra columns asked for (`by`), and what was skipped."""

    X: np.ndarray
    y: np.ndarray
    groups: np.ndarray
    names: List[str]
    cases: List[str]
    group_keys: List[str]
    columns: Dict[str, List[str]] = field(default_factory=dict)
    skipped_failed: int = 0
    notes: List[str] = field(default_factory=list)


#: results.csv at most this many bytes (a batch of 10^5 cases of 200 columns is about 200 MB)
MAX_RESULTS_BYTES = 512 << 20
#: the columns every batch's results.csv has that classify reads
REQUIRED_COLUMNS = ("case", "status")


def _read_results(batch: Path) -> Tuple[List[str], List[Dict[str, str]], List[str]]:
    """(columns, rows, swept keys) of a batch folder's results.csv and results.json, checked before use: a
    regular file of at most MAX_RESULTS_BYTES, UTF-8 text without NUL bytes, CSV whose fields are within the
    csv module's field limit, a header holding REQUIRED_COLUMNS once each, every row as many fields as the
    header. ClassifyError (exit 2) naming the file and the line otherwise."""
    import io
    import stat as stat_mod

    from ..batch.folder import read_marker

    if not batch.is_dir():
        raise ClassifyError(f"{batch}: not a folder")
    if read_marker(batch) is None:
        raise ClassifyError(f"{batch}: not a batch folder (no .hapamp-batch marker of hapamp batch)")
    path = batch / "results.csv"
    try:
        st = path.stat()
        if not stat_mod.S_ISREG(st.st_mode):
            raise ClassifyError(f"{path}: not a regular file")
        if st.st_size > MAX_RESULTS_BYTES:
            raise ClassifyError(f"{path}: {st.st_size} bytes is too large (at most {MAX_RESULTS_BYTES})")
        data = path.read_bytes()
    except OSError as e:
        raise ClassifyError(f"{path}: cannot read: {e.strerror or e}") from None
    nul = data.find(b"\0")
    if nul >= 0:
        raise ClassifyError(f"{path}: not a CSV text file (a NUL byte at byte {nul}: binary?)")
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        raise ClassifyError(f"{path}: not UTF-8 text (byte {e.start}); hapamp batch writes it in UTF-8") from None
    reader = csv.reader(io.StringIO(text, newline=""))
    try:
        header = next(reader, None)
        if not header:
            raise ClassifyError(f"{path}: empty (no header row)")
        missing = [c for c in REQUIRED_COLUMNS if c not in header]
        if missing:
            raise ClassifyError(f"{path}: no {missing[0]!r} column (a batch's results.csv starts with "
                                f"{', '.join(REQUIRED_COLUMNS)}); the columns are: {', '.join(header)[:300]}")
        dup = next((c for i, c in enumerate(header) if c in header[:i]), None)
        if dup is not None:
            raise ClassifyError(f"{path}: the column {dup[:80]!r} is there twice")
        rows = []
        for fields in reader:
            if not fields:
                continue  # a blank line
            if len(fields) != len(header):
                raise ClassifyError(f"{path}: line {reader.line_num}: {len(fields)} fields, the header has "
                                    f"{len(header)}")
            rows.append(dict(zip(header, fields)))
    except csv.Error as e:  # a field over csv's field limit (131072 characters), a stray quote ...
        raise ClassifyError(f"{path}: line {reader.line_num}: not readable as CSV: {e}") from None
    swept: List[str] = []
    try:
        doc = json.loads((batch / "results.json").read_text(encoding="utf-8"))
        keys = doc.get("swept_keys") if isinstance(doc, dict) else None
        if isinstance(keys, list) and all(isinstance(k, str) for k in keys):
            swept = list(keys)
    except (OSError, ValueError):
        pass
    return list(header), rows, swept


def _case_folder(batch: Path, r: Mapping[str, str]) -> Path:
    """A row's case folder: its `folder` column (or cases/<case>), a relative path inside the batch folder."""
    from pathlib import PurePosixPath

    text = r.get("folder") or f"cases/{r['case']}"
    rel = PurePosixPath(text.replace("\\", "/"))
    if not r.get("case") or rel.is_absolute() or ".." in rel.parts or not rel.parts:
        raise ClassifyError(f"{batch / 'results.csv'}: case {str(r.get('case'))[:40]!r}: its folder {text[:80]!r} is "
                            "not a folder inside the batch (cases/<id> or failed/<id>)")
    return batch.joinpath(*rel.parts)


def seed_keys(columns: Sequence[str], swept: Sequence[str]) -> List[str]:
    """The swept keys that carry a seed: `seed` and `*.seed`, in column order."""
    return [c for c in columns if c in swept and (c == "seed" or c.endswith(".seed"))]


def _finite(v: str) -> bool:
    try:
        return math.isfinite(float(v))
    except (TypeError, ValueError):
        return False


def load_dataset(batch, label: str = "name", group: Optional[str] = None, by: Sequence[str] = (),
                 where: Mapping[str, str] = None) -> Dataset:
    """The dataset of a batch folder (see the module docstring); ClassifyError for bad input."""
    batch = Path(batch)
    cols, rows, swept = _read_results(batch)
    for what, key in [("--label", label)] + [("--group", group)] * (group is not None) + \
            [("--by", b) for b in by] + [("--where", k) for k in (where or {})]:
        if key not in cols:
            raise ClassifyError(f"{batch / 'results.csv'}: {what} {key!r} is not a column; the columns are: "
                                f"{', '.join(cols)}")
    gkeys = [group] if group is not None else seed_keys(cols, swept)
    if not gkeys:
        raise ClassifyError(f"{batch}: no seed among the swept keys ({', '.join(swept) or 'none'}): the folds "
                            "cannot be grouped by seed; sweep `seed` or give --group KEY")
    ok = [r for r in rows if r.get("status") == "ok"]
    failed = len(rows) - len(ok)
    for k, v in (where or {}).items():
        ok = [r for r in ok if _same(r.get(k), v)]
    if not ok:
        raise ClassifyError(f"{batch}: no ok case to classify ({failed} failed or pending"
                            + (", none matches --where" if where else "") + ")")
    notes = []
    felt = [c for c in cols if c.startswith(FELT_PREFIX)]
    felt_used = [c for c in felt if all(_finite(r.get(c)) for r in ok)]
    if not felt:
        notes.append("no felt.iso.* columns in results.csv: features from the master's spectra only")
    elif len(felt_used) < len(felt):
        notes.append(f"felt.iso columns not finite for every case, left out: "
                     f"{', '.join(c for c in felt if c not in felt_used)}")
    X, used, bad = [], [], []
    for r in ok:
        try:
            v = feat.run_features(_case_folder(batch, r) / "signals.npz")
        except feat.FeatureError as e:  # e.g. a window too short for the band grid: skipped, counted
            bad.append(f"case {r['case']}: {e}")
            continue
        X.append(np.concatenate([v, [float(r[c]) for c in felt_used]]))
        used.append(r)
    if bad:
        notes.append(f"{len(bad)} ok cases skipped, their features could not be computed (first: {bad[0]})")
    if not used:
        raise ClassifyError(f"{batch}: no case gives the features ({bad[0]})")
    ok = used
    groups = np.array(["|".join(f"{k}={r.get(k)}" for k in gkeys) for r in ok])
    return Dataset(X=np.asarray(X, dtype=float), y=np.array([r.get(label) or "" for r in ok]), groups=groups,
                   names=feat.feature_names() + felt_used, cases=[r["case"] for r in ok], group_keys=gkeys,
                   columns={b: [r.get(b) for r in ok] for b in by}, skipped_failed=failed + len(bad),
                   notes=notes)


def _same(a, b) -> bool:
    if a == b:
        return True
    try:
        return float(a) == float(b)
    except (TypeError, ValueError):
        return False


def check_folds(y, groups, folds: int) -> None:
    """ClassifyError unless there are >= 2 classes and every class has cases in >= folds seed groups."""
    classes = sorted(set(np.asarray(y).tolist()))
    if len(classes) < 2:
        raise ClassifyError(f"one class only ({classes[0] if classes else 'none'!r}): nothing to tell apart")
    if folds < 2:
        raise ClassifyError(f"--folds must be >= 2, got {folds}")
    few = []
    for c in classes:
        n = len(set(np.asarray(groups)[np.asarray(y) == c]))
        if n < folds:
            few.append(f"{c!r} ({n})")
    if few:
        raise ClassifyError(f"too few seeds per class for {folds} grouped folds: every class needs cases of at "
                            f"least {folds} seeds; {', '.join(few)} have fewer")


def _model():
    from sklearn.linear_model import LogisticRegression
    from sklearn.pipeline import make_pipeline
    from sklearn.preprocessing import StandardScaler

    return make_pipeline(StandardScaler(), LogisticRegression(C=1.0, max_iter=5000))


def splits(y, groups, folds: int = DEFAULT_FOLDS, random_state: int = RANDOM_STATE):
    """The StratifiedGroupKFold splitter and its (train, test) index pairs; a shared group raises."""
    from sklearn.model_selection import StratifiedGroupKFold

    cv = StratifiedGroupKFold(n_splits=folds, shuffle=True, random_state=random_state)
    pairs = list(cv.split(np.zeros(len(y)), y, groups))
    g = np.asarray(groups)
    for tr, te in pairs:
        shared = set(g[tr]) & set(g[te])
        if shared:  # StratifiedGroupKFold's promise, checked
            raise AssertionError(f"a seed group in both train and test: {sorted(shared)[:3]}")
    return cv, pairs


def cross_validate(X, y, groups, names: Sequence[str], folds: int = DEFAULT_FOLDS,
                   permutations: int = DEFAULT_PERMUTATIONS, random_state: int = RANDOM_STATE) -> Dict[str, Any]:
    """Grouped stratified k-fold accuracy, spread, chance, permutation p-value, confusion, hardest pairs and
    feature importances (module docstring). X: cases x features; y: labels; groups: the seed group of each."""
    import warnings

    from sklearn.model_selection import PredefinedSplit, permutation_test_score

    X = np.asarray(X, dtype=float)
    y = np.asarray(y)
    groups = np.asarray(groups)
    check_folds(y, groups, folds)
    if not np.all(np.isfinite(X)):
        bad = [names[j] for j in np.where(~np.all(np.isfinite(X), axis=0))[0]]
        raise ClassifyError(f"features not finite for some case: {', '.join(bad[:5])}")
    labels = sorted(set(y.tolist()))
    idx = {c: i for i, c in enumerate(labels)}
    cv, pairs = splits(y, groups, folds, random_state)
    pred = np.empty(len(y), dtype=object)
    fold_acc, coefs, fold_doc = [], [], []
    from threadpoolctl import threadpool_limits  # a scikit-learn dependency

    # one BLAS/OpenMP thread: these fits are tiny, and threads on a shared machine cost 10x their work
    with warnings.catch_warnings(), threadpool_limits(1):
        warnings.simplefilter("ignore")  # convergence chatter on tiny synthetic sets
        for tr, te in pairs:
            m = _model().fit(X[tr], y[tr])
            pred[te] = m.predict(X[te])
            fold_acc.append(float(np.mean(pred[te] == y[te])))
            coefs.append(np.abs(m[-1].coef_).mean(axis=0))
            fold_doc.append({"test_groups": sorted(set(groups[te].tolist())), "test_cases": int(len(te)),
                             "accuracy": fold_acc[-1]})
        # the same folds for the permuted labels: a PredefinedSplit of the folds above (permutation_test_score
        # permutes y within `groups`, and the folds must not change with the permutation)
        test_fold = np.empty(len(y), dtype=int)
        for i, (_, te) in enumerate(pairs):
            test_fold[te] = i
        score, perm, p = permutation_test_score(_model(), X, y, groups=groups, cv=PredefinedSplit(test_fold),
                                                n_permutations=permutations, random_state=random_state,
                                                scoring="accuracy")
    conf = np.zeros((len(labels), len(labels)), dtype=int)
    for t, q in zip(y, pred):
        conf[idx[t], idx[q]] += 1
    counts = conf.sum(axis=1)
    hard = []
    for i in range(len(labels)):
        for j in range(i + 1, len(labels)):
            mix = conf[i, j] + conf[j, i]
            if mix:
                hard.append({"pair": [labels[i], labels[j]], "confused": int(mix),
                             "rate": float(mix / (counts[i] + counts[j]))})
    hard.sort(key=lambda h: (-h["rate"], h["pair"]))
    imp = np.mean(coefs, axis=0)
    order = np.argsort(-imp)
    return {
        "accuracy": float(np.mean(pred == y)),
        "accuracy_std": float(np.std(fold_acc)),
        "fold_accuracies": fold_acc,
        "chance_level": float(counts.max() / counts.sum()),
        "p_value": float(p),
        "permutation": {"n": int(permutations), "score": float(score), "mean": float(np.mean(perm)),
                        "std": float(np.std(perm))},
        "labels": labels,
        "counts": counts.tolist(),
        "confusion": conf.tolist(),
        "hardest_pairs": hard[:HARDEST],
        "features": [{"name": names[j], "importance": float(imp[j])} for j in order[:TOP_FEATURES]],
        "folds": fold_doc,
        "n_cases": int(len(y)),
        "n_groups": int(len(set(groups.tolist()))),
        "model": "StandardScaler + LogisticRegression(C=1, multinomial, L2)",
        "cv": f"StratifiedGroupKFold(n_splits={folds}, shuffle=True, random_state={random_state})",
    }


def _by_value(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return v


def classify_by(ds: Dataset, by: Sequence[str], folds: int = DEFAULT_FOLDS,
                permutations: int = DEFAULT_PERMUTATIONS) -> List[Dict[str, Any]]:
    """cross_validate on each combination of the `by` columns' values, sorted by them."""
    keys = sorted({tuple(ds.columns[b][i] for b in by) for i in range(len(ds.y))},
                  key=lambda t: tuple((0, _by_value(v)) if isinstance(_by_value(v), float) else (1, str(v))
                                      for v in t))
    out = []
    for combo in keys:
        sel = np.array([all(ds.columns[b][i] == v for b, v in zip(by, combo)) for i in range(len(ds.y))])
        try:
            r = cross_validate(ds.X[sel], ds.y[sel], ds.groups[sel], ds.names, folds, permutations)
        except ClassifyError as e:  # this subset only (e.g. its failed cases leave too few seeds): recorded
            r = {"accuracy": None, "accuracy_std": None, "chance_level": None, "p_value": None,
                 "n_cases": int(sel.sum()), "reason": str(e)}
        out.append({"by": {b: _by_value(v) for b, v in zip(by, combo)}, **r})
    return out


def parting(results: List[Dict[str, Any]], by: Sequence[str], folds: int) -> Optional[Dict[str, Any]]:
    """With two `by` keys: per value of the first, whether the second key's accuracies differ by more than
    twice the standard error of the difference (module docstring); the first value where they do."""
    if len(by) != 2:
        return None
    xs = sorted({r["by"][by[0]] for r in results}, key=lambda v: (isinstance(v, str), v))
    lines = sorted({r["by"][by[1]] for r in results}, key=lambda v: (isinstance(v, str), v))
    if len(lines) != 2:
        return None
    rows, first = [], None
    for x in xs:
        a = [next((r for r in results if r["by"][by[0]] == x and r["by"][by[1]] == ln), None) for ln in lines]
        if None in a or any(r["accuracy"] is None for r in a):
            continue
        diff = a[1]["accuracy"] - a[0]["accuracy"]
        se = math.sqrt((a[0]["accuracy_std"] ** 2 + a[1]["accuracy_std"] ** 2) / folds)
        parts = abs(diff) > 2.0 * se
        rows.append({by[0]: x, "accuracy": {str(ln): r["accuracy"] for ln, r in zip(lines, a)},
                     "difference": diff, "standard_error": se, "parted": bool(parts)})
        if parts and first is None:
            first = x
    return {"key": by[0], "between": [by[1], lines], "rule": "|difference| > 2 sqrt((std_1^2 + std_2^2) / folds)",
            "levels": rows, "first_parted": first}


# --- figures -----------------------------------------------------------------

def _pyplot(path):
    """matplotlib.pyplot, on Agg when the figure goes to a file (a notebook keeps its own backend)."""
    import matplotlib
    if path is not None:
        matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt
    return plt


def _finish(plt, fig, path):
    """Lay fig out; return it (path None: a notebook shows it) or write it at path (110 dpi) and close it."""
    fig.tight_layout()
    if path is None:
        return fig
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return None


def confusion_figure(result: Mapping[str, Any], path=None, title: str = ""):
    """The confusion matrix, each row normalised to the true class's count (counts written in the cells)."""
    plt = _pyplot(path)

    labels = result["labels"]
    conf = np.asarray(result["confusion"], dtype=float)
    frac = conf / np.maximum(conf.sum(axis=1, keepdims=True), 1.0)
    n = len(labels)
    fig, ax = plt.subplots(figsize=(1.2 + 0.75 * n, 0.9 + 0.65 * n))
    im = ax.imshow(frac, vmin=0.0, vmax=1.0, cmap="Blues")
    for i in range(n):
        for j in range(n):
            if conf[i, j]:
                ax.text(j, i, f"{int(conf[i, j])}", ha="center", va="center",
                        color="white" if frac[i, j] > 0.5 else "black", fontsize=8)
    ax.set_xticks(range(n), labels, rotation=45, ha="right", fontsize=8)
    ax.set_yticks(range(n), labels, fontsize=8)
    ax.set_xlabel("predicted")
    ax.set_ylabel("true")
    head = f"{title}\n" if title else ""  # what was classified: the batch (write_classify)
    ax.set_title(head + f"accuracy {result['accuracy']:.3f} +- {result['accuracy_std']:.3f} "
                 f"(chance {result['chance_level']:.3f}, p = {result['p_value']:.3g})", fontsize=9)
    fig.colorbar(im, ax=ax, fraction=0.046, label="fraction of the true class")
    return _finish(plt, fig, path)


def accuracy_figure(results: List[Dict[str, Any]], by: Sequence[str], path=None, title: str = ""):
    """Accuracy (with the per-fold spread) against the first `by` key's values, one line per value of the
    second; the chance level dashed. The x axis is categorical (the values in order), labelled with the key's
    unit; title: what was classified (the batch)."""
    plt = _pyplot(path)

    xs = sorted({r["by"][by[0]] for r in results}, key=lambda v: (isinstance(v, str), v))
    lines = sorted({r["by"].get(by[1]) if len(by) > 1 else None for r in results},
                   key=lambda v: (isinstance(v, str), v if v is not None else 0))
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for ln in lines:
        pts = [(xs.index(r["by"][by[0]]), r) for r in results
               if (len(by) < 2 or r["by"][by[1]] == ln) and r["accuracy"] is not None]
        pts.sort(key=lambda p: p[0])
        ax.errorbar([p[0] for p in pts], [p[1]["accuracy"] for p in pts], yerr=[p[1]["accuracy_std"] for p in pts],
                    marker="o", capsize=3, label=f"{by[1]} = {ln:g}" if isinstance(ln, float) else
                    (f"{by[1]} = {ln}" if ln is not None else "accuracy"))
    chance = max((r["chance_level"] for r in results if r["chance_level"] is not None), default=0.0)
    ax.axhline(chance, ls="--", color="grey", label=f"chance {chance:.2f}")
    ax.set_xticks(range(len(xs)), [f"{x:g}" if isinstance(x, float) else str(x) for x in xs])
    from ..results.labels import axis_label
    ax.set_xlabel(axis_label([by[0]]))
    ax.set_ylabel("cross-validated accuracy (fraction)")
    if title:
        ax.set_title(title, fontsize=9)
    ax.set_ylim(0.0, 1.05)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return _finish(plt, fig, path)


# --- the folder -----------------------------------------------------------------

def layout():
    from ..results.runfolder import MARKER, Layout

    return Layout("classify folder", frozenset({MARKER, "classify.json", "features.csv", "versions.json"}),
                  frozenset({"confusion.png", "accuracy.png"}), (MARKER, "classify.json", "features.csv"),
                  kind="classify")


def classify(batch, label: str = "name", group: Optional[str] = None, by: Sequence[str] = (),
             where: Mapping[str, str] = None, folds: int = DEFAULT_FOLDS,
             permutations: int = DEFAULT_PERMUTATIONS) -> Tuple[Dataset, Dict[str, Any]]:
    """Load a batch folder's dataset and classify it (and its `by` subsets); (dataset, classify.json's doc)."""
    if len(by) > 2:
        raise ClassifyError(f"--by: at most two keys, got {len(by)}")
    if permutations < 1:
        raise ClassifyError(f"--permutations must be >= 1, got {permutations}")
    ds = load_dataset(batch, label=label, group=group, by=by, where=where)
    check_folds(ds.y, ds.groups, folds)
    doc: Dict[str, Any] = {"batch": str(Path(batch).absolute()), "label": label, "group_keys": ds.group_keys,
                           "where": dict(where or {}), "skipped_failed": ds.skipped_failed, "notes": ds.notes,
                           "signals": list(feat.MASTER_SIGNALS), "feature_names": ds.names}
    doc.update(cross_validate(ds.X, ds.y, ds.groups, ds.names, folds, permutations))
    if by:
        doc["by_keys"] = list(by)
        doc["by"] = classify_by(ds, by, folds, permutations)
        doc["parting"] = parting(doc["by"], by, folds)
    return ds, doc


def write_classify(out, ds: Dataset, doc: Mapping[str, Any], overwrite: bool = False) -> Path:
    """The classify folder (runfolder.publish: whole or not at all): classify.json, features.csv (case, label,
    group, features), versions.json, figures/confusion.png (and accuracy.png with `by`)."""
    from ..results import runfolder
    from ..results.analysis import to_jsonable
    from ..version import versions
    from ..results.runfolder import FIGURES

    lay = layout()
    out = Path(out).absolute()
    runfolder.check_target(out, overwrite, lay)

    def fill(tmp: Path) -> None:
        (tmp / "classify.json").write_text(json.dumps(to_jsonable(doc), indent=1, allow_nan=False) + "\n")
        v = versions()
        try:
            import sklearn
            v["scikit-learn"] = sklearn.__version__
        except ImportError:  # pragma: no cover
            pass
        (tmp / "versions.json").write_text(json.dumps(v, indent=2) + "\n")
        with open(tmp / "features.csv", "w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh, lineterminator="\n")
            w.writerow(["case", "label", "group"] + ds.names)
            for c, yy, g, row in zip(ds.cases, ds.y, ds.groups, ds.X):
                w.writerow([c, yy, g] + [repr(float(x)) for x in row])
        (tmp / FIGURES).mkdir()
        what = f"batch {Path(str(doc.get('batch', ''))).name}: label {doc.get('label')}"
        confusion_figure(doc, tmp / FIGURES / "confusion.png", title=what)
        if doc.get("by"):
            accuracy_figure(doc["by"], doc["by_keys"], tmp / FIGURES / "accuracy.png", title=what)

    return runfolder.publish(out, fill, overwrite, lay)
