# Bad input of every kind: a clear error, and every file as it was.
commented.task discard demo_1 9
commented.task discard demo_2 1
commented.task choose demo_1 1 "near(robot, box)"
broken.task discard broken 1
commented.task --json '{"op": "choose", "task": "demo_1"'
commented.task --json '{"op": "chose", "task": "demo_1"}'
commented.task chose demo_1 1
commented.task choose demo_1
missing.task accept demo_1 1
- accept demo_1 2 < commented.task
- accept demo_1 2 --dry-run < commented.task
