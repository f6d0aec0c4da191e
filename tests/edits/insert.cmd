commented.task insert demo_1 3 "backward until movedBy(0.2) @(1.02, 1.40, 90) seen { clear(back) }"
commented.task insert demo_1 5.3 neutral
