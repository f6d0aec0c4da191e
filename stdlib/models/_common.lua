-- Helpers of the standard predicate models, loaded before them; yours may use them too.
--
-- Units: metres and radians everywhere (deg(90) turns degrees into radians); angles
-- counter-clockwise, x forward and y left in the robot's frame (REP-103).
--
-- A model is declared with  model "name" { ... }  (see at.lua for one annotated in
-- full) and tuned with  tune("name", { parameter = value })  from your own file.
-- Every function of a model receives:
--   frame  what the robot senses now:
--          frame.time (s); frame.pose {x, y, yaw} (the true or tracked pose when the robot
--          knows it, else odometry); frame.odometry {x, y, yaw}; frame.bumpers
--          {front, back, left, right} (booleans); frame.fiducials, a list of
--          {id, range, bearing} (id 0: seen, too far to read); frame.scans, a list of
--          {sensor, mount = {x, y, yaw}, angle_min, angle_increment, range_min,
--          range_max, ranges = {...}} (ranges[i] at angle_min + (i - 1) * angle_increment
--          in the sensor's frame; range_max where nothing was hit).
--   ctx    what the robot knows beyond the frame:
--          ctx.start {x, y, yaw}: the pose when the current motor state began;
--          ctx.turned: the signed turn since then (radians, unwrapped: two full turns
--          are 4 pi); ctx.robot {radius, reach = {front, back, left, right}}: how far
--          the footprint reaches from the robot's centre on each side; ctx.objects, a
--          list of {name, id, x, y} (id: its fiducial, 0 for none; x, y: where it is,
--          when the world knows it, else nil); ctx.occupied(x, y), when the robot has a
--          map of its room: whether the map shows an obstacle at (x, y).
--   p      the model's parameters, as declared and then tuned.
-- test(args, frame, ctx, p) is also given the atom's arguments: numbers in metres and
-- radians, words as strings ("front", "center", "near", an object's name, "robot"),
-- and "_" for any.

local pi = math.pi
local cos, sin, huge = math.cos, math.sin, math.huge

-- Degrees to radians.
function deg(d) return d * (pi / 180) end

-- The angle a, wrapped into (-pi, pi].
function wrap(a)
  a = math.fmod(a + pi, 2 * pi)
  if a <= 0 then a = a + 2 * pi end
  return a - pi
end

-- The sides of the robot, and where each faces in its frame.
SIDES = { "front", "back", "left", "right" }
SIDE_ANGLE = { front = 0, left = pi / 2, back = pi, right = -pi / 2 }

-- The directions of a scan's beams in the robot's frame, the cosines and sines of
-- mount.yaw + angle_min + (i - 1) * angle_increment, worked out once per sensor (and
-- again if its geometry changes).
local beam_directions = {}
local function directions_of(scan)
  local n, mount = #scan.ranges, scan.mount
  local known = beam_directions[scan.sensor]
  if known and known.yaw == mount.yaw and known.first == scan.angle_min
      and known.step == scan.angle_increment and known.n == n then
    return known
  end
  known = { yaw = mount.yaw, first = scan.angle_min, step = scan.angle_increment, n = n, cos = {}, sin = {} }
  local first = mount.yaw + scan.angle_min
  for i = 1, n do
    local a = first + (i - 1) * scan.angle_increment
    known.cos[i], known.sin[i] = cos(a), sin(a)
  end
  beam_directions[scan.sensor] = known
  return known
end

-- How far the nearest obstacle is from each side of the robot: { front = ..., back =
-- ..., left = ..., right = ... }. A beam's end p = (x, y), in the robot's frame, belongs
-- to a side when the angle between p and the side's direction is at most half_width
-- (taken as 90 degrees if larger): to the front when x > 0 and x^2 >= |p|^2 cos^2(half_width),
-- to the back when x <= 0 and the same holds, and likewise left (y > 0) and right with y.
-- Its distance from that side is how far it lies beyond the footprint's reach there
-- (x - reach.front for the front, -x - reach.back for the back, ...). A side's clearance
-- is the smallest such distance (never below 0), math.huge when no beam on that side
-- hit anything. Worked out once per frame and half width, all four sides in one pass.
function clearances(frame, ctx, half_width)
  local cache = frame._clearances
  if not cache then cache = {}; frame._clearances = cache end
  local known = cache[half_width]
  if known then return known end
  local reach = ctx.robot.reach
  local rf, rb, rl, rr = reach.front, reach.back, reach.left, reach.right
  local bf, bb, bl, br = huge, huge, huge, huge
  local c = cos(half_width)
  local c2 = c > 0 and c * c or 0
  local scans = frame.scans
  for k = 1, #scans do
    local scan = scans[k]
    local directions = directions_of(scan)
    local dc, ds = directions.cos, directions.sin
    local mx, my, range_max, ranges = scan.mount.x, scan.mount.y, scan.range_max, scan.ranges
    for i = 1, #ranges do
      local r = ranges[i]
      if r < range_max then
        local x, y = mx + r * dc[i], my + r * ds[i]
        local xx, yy = x * x, y * y
        local least = (xx + yy) * c2
        if x > 0 then
          if xx >= least and x - rf < bf then bf = x - rf end
        elseif xx >= least and -x - rb < bb then bb = -x - rb end
        if y > 0 then
          if yy >= least and y - rl < bl then bl = y - rl end
        elseif yy >= least and -y - rr < br then br = -y - rr end
      end
    end
  end
  known = { front = bf > 0 and bf or 0, back = bb > 0 and bb or 0, left = bl > 0 and bl or 0,
            right = br > 0 and br or 0 }
  cache[half_width] = known
  return known
end

-- The clearance of one side (see clearances()).
function clearance(frame, ctx, side, half_width)
  return clearances(frame, ctx, half_width)[side]
end

-- Whether test(side) holds for the side named, or for any side when it is "_".
function on_side(side, test)
  if side ~= "_" then return test(side) end
  for _, s in ipairs(SIDES) do
    if test(s) then return true end
  end
  return false
end

-- The world objects a model's argument names: a name, a fiducial id, "robot" or "_".
-- Returns a list of {name, id, x, y}; an id no object has gives one nameless entry;
-- "robot" gives none (the robot is not one of its world's objects).
function objects_named(what, ctx)
  if what == "_" then return ctx.objects end
  if what == "robot" then return {} end
  if type(what) == "number" then
    for _, o in ipairs(ctx.objects) do
      if o.id == what then return { o } end
    end
    return { { id = what } }
  end
  for _, o in ipairs(ctx.objects) do
    if o.name == what then return { o } end
  end
  local names = {}
  for i, o in ipairs(ctx.objects) do names[i] = o.name end
  if #names == 0 then error("there is no object named '" .. what .. "': this world has no objects", 0) end
  error("there is no object named '" .. what .. "' (the objects: " .. table.concat(names, ", ") .. ")", 0)
end

-- The name an observation should use for a fiducial id: its object's, or the id.
function object_name(id, ctx)
  for _, o in ipairs(ctx.objects) do
    if o.id == id and id ~= 0 then return o.name end
  end
  return id
end

-- Shapes for the editor's overlay, in world coordinates.
function circle(x, y, radius) return { kind = "circle", x = x, y = y, radius = radius } end
function segment(x1, y1, x2, y2) return { kind = "segment", x = x1, y = y1, x2 = x2, y2 = y2 } end
-- The wedge of a circle from angle `from` counter-clockwise to `to`.
function sector(x, y, radius, from, to)
  return { kind = "sector", x = x, y = y, radius = radius, from = from, to = to }
end
function label(x, y, text) return { kind = "label", x = x, y = y, text = text } end

-- The wedges that a side's sector covers around the robot, out to `distance` beyond
-- its footprint, in world coordinates: the side named, or all four for "_".
function side_sectors(frame, ctx, side, half_width, distance)
  local pose, shapes = frame.pose, {}
  for _, s in ipairs(SIDES) do
    if side == "_" or side == s then
      local direction = pose.yaw + SIDE_ANGLE[s]
      shapes[#shapes + 1] = sector(pose.x, pose.y, ctx.robot.reach[s] + distance, direction - half_width,
                                   direction + half_width)
    end
  end
  return shapes
end

-- --- words for people: the sentences of describe(args, p) ------------------------------

-- A number as a person reads it: at most two decimals, no trailing zeros ("1.45", "2").
function words_number(x)
  local hundredths = math.floor(math.abs(x) * 100 + 0.5)
  local sign = (x < 0 and hundredths > 0) and "-" or ""
  if hundredths % 100 == 0 then return sign .. string.format("%d", hundredths // 100) end
  if hundredths % 10 == 0 then return sign .. string.format("%.1f", hundredths / 100) end
  return sign .. string.format("%.2f", hundredths / 100)
end

-- An angle (radians) in whole degrees, as the text writes it: "90°".
function words_degrees(a) return words_number(math.floor(a * 180 / pi + 0.5)) .. "°" end

-- An object as a person names it: "the target", "the robot", "fiducial 7", "something".
function words_object(what)
  if what == "_" then return "something" end
  if tonumber(what) then return "fiducial " .. tostring(what) end
  return "the " .. tostring(what)
end

-- A side of the robot: "in front", "behind", "on the left", "on the right", "on any side".
local SIDE_WORDS = { front = "in front", back = "behind", left = "on the left", right = "on the right", _ = "on any side" }
function words_side(side) return SIDE_WORDS[side] or ("on the " .. tostring(side)) end
