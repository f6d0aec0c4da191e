commented.task motor demo_1 5 sideways
commented.task motor demo_1 1 forward
commented.task motor demo_1 5 forward
