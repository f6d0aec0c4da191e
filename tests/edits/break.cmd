commented.task break demo_1 "adjacent(front)"
commented.task break_not demo_1 4 "clear(front) and clear(left)"
commented.task break patrol "adjacent(front)"
