commented.task discard demo_1 4.2
commented.task discard demo_1 3
commented.task discard patrol 1
