# What a lockstep client allows the simulator (`spbd ros serve --lockstep`): advance
# until `until` (simulated time), with the robot's command held meanwhile. The world waits
# for every robot's client; a later message replaces the command at once.
time until
float64 linear   # m/s, forward positive
float64 angular  # rad/s, counter-clockwise positive
