commented.task param demo_1 1 movedBy distance --undo-file undo.json
--json "$(cat undo.json)" commented.task
