commented.task --json '{"op": "choose", "task": "demo_1", "step": "3", "atom": "clear(left)"}'
commented.task --json '{"op": "discard", "task": "demo_1", "step": 1}' --dry-run
