-- at(x, y): the robot is at (x, y), within a tolerance.
--
-- Every model is declared like this one. `signature` must match the predicate's line in
-- stdlib/predicates.txt (your own predicates declare theirs here); `achieve` names the
-- command that makes it true, if any; `params` are what a user may tune:
--   tune("at", { tolerance = 0.05 })
-- test() says whether an atom holds now; observe() lists the atoms that hold now, with
-- measured values, each as its list of arguments; draw() gives shapes for the editor;
-- describe() says the atom as a sentence for a person (the studio shows it beside it).
model "at" {
  signature = "at(x: coordinate, y: coordinate)",
  achieve = "goto",
  params = {
    tolerance = 0.10,  -- metres: how far from (x, y) the robot may be and still be there
  },
  test = function(args, frame, ctx, p)
    local dx, dy = frame.pose.x - args[1], frame.pose.y - args[2]
    return dx * dx + dy * dy <= p.tolerance * p.tolerance
  end,
  observe = function(frame, ctx, p)
    return { { frame.pose.x, frame.pose.y } }
  end,
  draw = function(args, frame, ctx, p)
    return { circle(args[1], args[2], p.tolerance) }
  end,
  describe = function(args, p)
    return "is at (" .. words_number(args[1]) .. ", " .. words_number(args[2]) .. ")"
  end,
}
