-- objectSpotted(what, where): the fiducial finder sees a fiducial of the object `what`
-- (its name, its fiducial id, or "_" for anything seen, even too far away to read its
-- id) to the left of, at the center of, or to the right of its field of view (or "_").
model "objectSpotted" {
  signature = "objectSpotted(what: object, where: bearing)",
  params = {
    center = deg(10),  -- half width of the center: bearings within it are "center"
  },
  test = function(args, frame, ctx, p)
    local what, where = args[1], args[2]
    local ids = {}
    if what ~= "_" then
      for _, o in ipairs(objects_named(what, ctx)) do
        if o.id and o.id ~= 0 then ids[o.id] = true end
      end
    end
    for _, f in ipairs(frame.fiducials) do
      if (what == "_" or ids[f.id]) and (where == "_" or where == bearing_name(f.bearing, p)) then
        return true
      end
    end
    return false
  end,
  observe = function(frame, ctx, p)
    local seen = {}
    for _, f in ipairs(frame.fiducials) do
      seen[#seen + 1] = { object_name(f.id, ctx), bearing_name(f.bearing, p) }
    end
    return seen
  end,
  draw = function(args, frame, ctx, p)
    local pose = frame.pose
    local where, range = args[2], 5.0
    local from, to = -p.center, p.center
    if where == "left" then from, to = p.center, deg(90)
    elseif where == "right" then from, to = deg(-90), -p.center
    elseif where == "_" then from, to = deg(-90), deg(90) end
    return { sector(pose.x, pose.y, range, pose.yaw + from, pose.yaw + to) }
  end,
  describe = function(args, p)
    local where = { left = " on the left", center = " straight ahead", right = " on the right", _ = "" }
    return "sees " .. words_object(args[1]) .. (where[args[2]] or (" " .. tostring(args[2])))
  end,
}

-- Where a bearing lies in the field of view: "left", "center" or "right".
function bearing_name(bearing, p)
  if bearing > p.center then return "left" end
  if bearing < -p.center then return "right" end
  return "center"
end
