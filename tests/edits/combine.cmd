commented.task combine loop forever patrol
commented.task combine or either demo_1 patrol_step
commented.task combine and both demo_1 patrol
