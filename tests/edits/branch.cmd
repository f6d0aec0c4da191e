commented.task branch patrol "adjacent(front)" patrol_step
commented.task unbranch patrol "adjacent( front )"
