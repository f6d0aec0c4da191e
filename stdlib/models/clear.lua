-- clear(side): nothing within `distance` of that side of the robot (or of every side,
-- for "_"), and its bumper is not pressed.
model "clear" {
  signature = "clear(side: direction)",
  params = {
    distance = 1.0,   -- metres beyond the robot's footprint that must be free
    sector = deg(45), -- half width of the sector that belongs to each side
  },
  test = function(args, frame, ctx, p)
    local function free(side)
      return not frame.bumpers[side] and clearance(frame, ctx, side, p.sector) > p.distance
    end
    if args[1] ~= "_" then return free(args[1]) end
    for _, side in ipairs(SIDES) do
      if not free(side) then return false end
    end
    return true
  end,
  observe = function(frame, ctx, p)
    local out = {}
    for _, side in ipairs(SIDES) do
      if not frame.bumpers[side] and clearance(frame, ctx, side, p.sector) > p.distance then
        out[#out + 1] = { side }
      end
    end
    return out
  end,
  draw = function(args, frame, ctx, p)
    return side_sectors(frame, ctx, args[1], p.sector, p.distance)
  end,
  describe = function(args, p)
    if args[1] == "_" then return "nothing close on any side" end
    return "nothing close " .. words_side(args[1])
  end,
}
