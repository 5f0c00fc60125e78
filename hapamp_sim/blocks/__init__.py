"""The blocks of the closed loop (sensors, observers, laws, actuators, operator, surface, contact, plant, the MuJoCo model)."""
