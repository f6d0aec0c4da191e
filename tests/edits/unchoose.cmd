commented.task unchoose demo_1 1 movedBy
