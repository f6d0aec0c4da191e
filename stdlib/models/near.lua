-- near(who, what): two things are within a range of distances of each other: the robot
-- ("robot") or a world object (its name or fiducial id), and another, or "_" for any
-- object. The robot's distance to an object is the fiducial finder's range when the
-- finder sees the object now, else the distance to where the world says it is; an
-- object that is neither seen nor placed is not near anything. A thing is not near
-- itself.

-- Stands for the robot itself among the objects.
ROBOT = { name = "robot" }

model "near" {
  signature = "near(who: object, what: object)",
  params = {
    min = 0.0,  -- metres between the two centres: from here...
    max = 1.0,  -- ...up to here they are near
  },
  test = function(args, frame, ctx, p)
    for _, a in ipairs(things_named(args[1], frame, ctx)) do
      for _, b in ipairs(things_named(args[2], frame, ctx)) do
        local d = distance_between(a, b, frame)
        if d and d >= p.min and d <= p.max and not same_thing(a, b) then return true end
      end
    end
    return false
  end,
  observe = function(frame, ctx, p)
    local out = {}
    for _, o in ipairs(things_named("_", frame, ctx)) do
      local d = distance_between(ROBOT, o, frame)
      if d and d >= p.min and d <= p.max then out[#out + 1] = { "robot", o.name or o.id } end
    end
    return out
  end,
  draw = function(args, frame, ctx, p)
    local shapes = {}
    local what = args[2] == "robot" and args[1] or args[2]
    for _, o in ipairs(things_named(what, frame, ctx)) do
      local x, y = place_of(o, frame)
      if x then shapes[#shapes + 1] = circle(x, y, p.max) end
    end
    return shapes
  end,
  describe = function(args, p)
    local who = args[1] == "robot" and "the robot" or words_object(args[1])
    return who .. " is near " .. (args[2] == "robot" and "the robot" or words_object(args[2]))
  end,
}

-- The things an argument names: "robot" the robot; "_" every object of the world and
-- every fiducial seen whose id belongs to none of them; else objects_named().
function things_named(what, frame, ctx)
  if what == "robot" then return { ROBOT } end
  if what ~= "_" then return objects_named(what, ctx) end
  local things = {}
  for i, o in ipairs(ctx.objects) do things[i] = o end
  for _, f in ipairs(frame.fiducials) do
    if f.id ~= 0 and object_name(f.id, ctx) == f.id then things[#things + 1] = { id = f.id } end
  end
  return things
end

-- Whether two entries of things_named() are the same thing.
function same_thing(a, b)
  return a == b or (a.name == nil and b.name == nil and a.id == b.id)
end

-- Where an object is now, in world coordinates: where the finder sees it, else where the
-- world says it is; nil if neither.
function place_of(o, frame)
  local pose = frame.pose
  if o == ROBOT then return pose.x, pose.y end
  for _, f in ipairs(frame.fiducials) do
    if o.id and o.id ~= 0 and f.id == o.id then
      local a = pose.yaw + f.bearing
      return pose.x + f.range * math.cos(a), pose.y + f.range * math.sin(a)
    end
  end
  return o.x, o.y
end

-- The distance between two objects (or the robot), or nil if one is nowhere known.
function distance_between(a, b, frame)
  if a == ROBOT or b == ROBOT then
    local o = a == ROBOT and b or a
    for _, f in ipairs(frame.fiducials) do
      if o.id and o.id ~= 0 and f.id == o.id then return f.range end
    end
  end
  local ax, ay = place_of(a, frame)
  local bx, by = place_of(b, frame)
  if not ax or not bx then return nil end
  local dx, dy = ax - bx, ay - by
  return math.sqrt(dx * dx + dy * dy)
end
