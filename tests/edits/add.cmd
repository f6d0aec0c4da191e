commented.task add demo_1 3 "clear(front)"
