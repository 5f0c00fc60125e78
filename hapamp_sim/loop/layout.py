"""What the loop logs: shared by simulate.py and scenario.py's checks (no imports, so the scenario
checks stay light). How far the surface extends is the surface's own (blocks/surface.py: margin)."""
from __future__ import annotations

# Logged signals: (name, unit, description), in the order of the log's rows; the write at the
# end of closed_loop follows this order (tests check each row against its physical meaning).
SIGNALS = (
    ("x_m", "m", "true master position"),
    ("x_r", "m", "true replica tip-equivalent position r*theta"),
    ("x_m_enc", "m", "master encoder position (what the controller sees)"),
    ("x_r_enc", "m", "replica encoder position r*theta_enc"),
    ("v_m", "m/s", "master pseudo-derivative velocity"),
    ("v_r", "m/s", "replica pseudo-derivative velocity"),
    ("f_m", "N", "master RFOB reaction force estimate"),
    ("f_r", "N", "replica RFOB reaction force estimate"),
    ("f_dis_m", "N", "master DOB disturbance estimate"),
    ("f_dis_r", "N", "replica DOB disturbance estimate"),
    ("f_r_true", "N", "true contact reaction on the replica, hinge torque / r"),
    ("f_contact", "N", "true contact normal force"),
    ("f_h", "N", "operator force on the master, +x push"),
    ("f_m_true", "N", "true master reaction force, -f_h"),
    ("i_m_ref", "A", "master current reference"),
    ("i_r_ref", "A", "replica current reference"),
    ("i_m", "A", "master current applied"),
    ("i_r", "A", "replica current applied"),
    ("x_platform", "m", "platform position"),
    ("surface_height", "m", "surface height under the tip, up positive"),
    ("xdd_m_ref", "m/s^2", "master acceleration reference"),
    ("xdd_r_ref", "m/s^2", "replica acceleration reference"),
)
