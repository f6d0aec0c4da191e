commented.task accept demo_1 2
commented.task accept demo_1 5
