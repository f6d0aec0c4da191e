commented.task choose demo_1 1 "at(1.02, 0.00)"
commented.task choose demo_1 2 orientation
