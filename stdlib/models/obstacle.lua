-- obstacle(side, how): the nearest obstacle on that side of the robot (any side, for
-- "_") is "near" (within `near` of its footprint) or "far" (beyond `near`, within
-- `far`); "_" for either.
model "obstacle" {
  signature = "obstacle(side: direction, how: band)",
  params = {
    near = 0.5,       -- metres beyond the footprint: up to here an obstacle is near
    far = 2.0,        -- and from there up to here, far; beyond, not an obstacle at all
    sector = deg(45), -- half width of the sector that belongs to each side
  },
  test = function(args, frame, ctx, p)
    local how = args[2]
    return on_side(args[1], function(side)
      local band = obstacle_band(clearance(frame, ctx, side, p.sector), p)
      return band ~= nil and (how == "_" or how == band)
    end)
  end,
  observe = function(frame, ctx, p)
    local out = {}
    for _, side in ipairs(SIDES) do
      local band = obstacle_band(clearance(frame, ctx, side, p.sector), p)
      if band then out[#out + 1] = { side, band } end
    end
    return out
  end,
  draw = function(args, frame, ctx, p)
    local reach = args[2] == "near" and p.near or p.far
    return side_sectors(frame, ctx, args[1], p.sector, reach)
  end,
  describe = function(args, p)
    local how = args[2] == "_" and "" or (args[2] .. " ")
    return "something " .. how .. words_side(args[1])
  end,
}

-- "near", "far" or nil for a clearance.
function obstacle_band(distance, p)
  if distance <= p.near then return "near" end
  if distance <= p.far then return "far" end
  return nil
end
