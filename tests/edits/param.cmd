commented.task param demo_1 1 movedBy distance
commented.task param patrol 2 goto far 1
commented.task param patrol 1 goto speed 1
commented.task param patrol 3 patrol_step legs
