# Trajectory-realism metrics (ADE/FDE/HD/SCR/MMD, matching, accumulators). Torch-free.
itraj_add_module(metrics DEPS interacttraj::scene)
