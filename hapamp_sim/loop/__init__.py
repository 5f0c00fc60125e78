"""The closed loop: jit support, the loop and its log layout, the compiled path."""

#: The closed-loop engines, the one list the CLI's --engine, batch, api, render and view read: "compiled"
#: (the numba kernel), "reference" (the same source as plain Python; the same signals to the last bit) and
#: "auto" (compiled when numba is installed; hapamp_sim.api.resolve_engine).
ENGINES = ("auto", "compiled", "reference")
