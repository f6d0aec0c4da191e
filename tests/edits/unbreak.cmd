commented.task unbreak patrol
commented.task unbreak patrol
