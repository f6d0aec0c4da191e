commented.task rename patrol_step leg
commented.task rename leg demo_1
