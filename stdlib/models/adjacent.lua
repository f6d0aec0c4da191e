-- adjacent(side): an obstacle touches, or nearly touches, that side of the robot (or
-- any side, for "_"): the bumper on that side is pressed, or a range sensor sees
-- something within `distance` of it (see clearance() in _common.lua).
model "adjacent" {
  signature = "adjacent(side: direction)",
  params = {
    distance = 0.10,  -- metres beyond the robot's footprint
    sector = deg(45), -- half width of the sector that belongs to each side
  },
  test = function(args, frame, ctx, p)
    return on_side(args[1], function(side)
      return frame.bumpers[side] or clearance(frame, ctx, side, p.sector) <= p.distance
    end)
  end,
  observe = function(frame, ctx, p)
    local out = {}
    for _, side in ipairs(SIDES) do
      if frame.bumpers[side] or clearance(frame, ctx, side, p.sector) <= p.distance then
        out[#out + 1] = { side }
      end
    end
    return out
  end,
  draw = function(args, frame, ctx, p)
    return side_sectors(frame, ctx, args[1], p.sector, p.distance)
  end,
  describe = function(args, p)
    return "touching something " .. words_side(args[1])
  end,
}
