"""The closed loop: jit support, the loop and its log layout, the compiled path."""
