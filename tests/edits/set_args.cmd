commented.task set_args demo_1 1 movedBy 1.0
commented.task -- set_args demo_1 5 at "-1, 2"
