-- The Lua module's test: a session opened from Lua defines, checks, edits, plays and
-- queries tasks, drives the robot, records a demonstration, and refuses bad arguments
-- with errors that name them. Run: LUA_CPATH=build/bindings/?.so lua5.4 module_test.lua SOURCE_DIR
local source = assert(arg[1], "usage: lua5.4 module_test.lua SOURCE_DIR")
local spbd = require "spbd"

local failures = 0
local function check(cond, what)
  if not cond then
    failures = failures + 1
    io.stderr:write("FAILED: " .. what .. "\n")
  end
end
local function has(text, part) return text ~= nil and text:find(part, 1, true) ~= nil end

-- Opening: a bad world is a reason, not a crash; a missing field is an error.
local none, why = spbd.open{world = source .. "/no/such.world"}
check(none == nil and has(why, "no/such.world"), "a missing world gives nil and the reason: " .. tostring(why))
local ok, err = pcall(spbd.open, {})
check(not ok and has(err, "world = \"FILE\" is needed"), "open without a world raises: " .. tostring(err))
none, why = spbd.open{world = source .. "/examples/worlds/patrol.world", robot = "stage"}
check(none == nil and has(why, "--robot takes sim, ros or ros:NAMESPACE"), "open with an unknown robot says what it takes: " .. tostring(why))
ok, err = pcall(spbd.open, {world = "x", start = {1, 2}})
check(not ok and has(err, "start = {x, y, degrees}"), "a short start raises: " .. tostring(err))

local s = assert(spbd.open{world = source .. "/examples/worlds/patrol.world", seed = 1})
check(spbd.version == "0.1.0", "the module has a version")

-- The document: defined exactly as typed, checked, formatted, edited and undone.
local typed = "task square(side = 1) {\n  loop 4 { forward until movedBy(side);   turn_left until turnedBy(90) }\n}"
local defined, said = s:define(typed)
check(defined and said == "defined square\n", "define: " .. tostring(said))
check(s:text() == typed .. "\n", "the text is as typed")
check(#s:tasks() == 1 and s:tasks()[1] == "square", "tasks lists the task")
local good, problems = s:check()
check(good and problems == "no problems\n", "check: " .. tostring(problems))
local fine, canonical = s:formatted()
check(fine and has(canonical, "    forward until movedBy(side)\n    turn_left until turnedBy(90)\n"), "formatted: " .. tostring(canonical))
local bad, message = s:define("task broken { forward until }")
check(not bad and has(message, "lua:1:"), "a broken definition says where: " .. tostring(message))
local edited, hunk = s:edit{"choose", "square", "1", "clear(front)"}
check(not edited, "an edit that does not apply is refused: " .. tostring(hunk))
ok, err = pcall(s.edit, s, {"choose", 1})
check(not ok and has(err, "a list of strings is wanted"), "edit words must be strings: " .. tostring(err))

-- Playback, with trace events to a Lua function.
local events = {}
s:on_event(function(e) events[#events + 1] = e end)
local ran, ended = s:run("square", {side = 0.5})
check(ran and has(ended, "completed at"), "run square: " .. tostring(ended))
check(#events > 8 and events[1].kind == "start", "trace events reach Lua: " .. #events)
local x, y, heading = s:pose()
check(math.abs(x) < 0.15 and math.abs(y) < 0.15, "the square ends where it began: " .. x .. ", " .. y)
check(s:time() > 10, "robot time went on")
local done, noted, failed = s:run("square", {side = 0.2}, {seconds = 1})
check(done and has(noted, "at "), "run for a second pauses: " .. tostring(noted))
check(failed == nil, "no callback error")
s:stop()

-- A failing on_event function ends nothing; its error comes back once.
s:on_event(function() error("boom") end)
local r1, t1, e1 = s:run("square", {side = 0.2})
check(r1 and has(e1, "boom"), "a callback's error is the third value: " .. tostring(e1))
s:on_event(nil)
ok, err = pcall(s.run, s, "square", {side = {}})
check(not ok and has(err, "arguments are name = number"), "a table argument raises: " .. tostring(err))

-- Queries and facts.
local asked, answer = s:query("orientation(_)")
check(asked and has(answer, "orientation("), "query: " .. tostring(answer))
local seen, facts = s:facts()
check(seen and has(facts, "at("), "facts: " .. tostring(facts))

-- Driving, and a demonstration recorded and compiled.
local folder = os.tmpname()
os.remove(folder)
local recording = folder .. ".json"
check(s:demo_start(recording), "demo_start")
local queued, said = s:drive("move_by", 0.5)
check(queued and said == "move_by(0.5) queued: the demonstration carries it out as it is advanced\n",
      "drive says it queued the command: " .. tostring(said))
check(s:advance(), "advance the demonstration")
check(s:drive("turn_by", 90) and s:advance(), "drive turn_by")
local stopped, summary = s:demo_stop()
check(stopped and has(summary, "recorded 4 transitions"), "demo_stop: " .. tostring(summary))
local compiled, text = s:demo_compile("hop")
check(compiled and has(text, "forward until movedBy(0.50)") and has(text, "turn_left until turnedBy(90)"),
      "demo_compile: " .. tostring(text))
local back, began = s:reset("hop")
check(back and has(began, "where the demonstration of 'hop' began"), "reset(task): " .. tostring(began))
os.remove(recording)
-- A commanded turn that happens to end facing the target is the turn commanded: the
-- target, seen by chance, stays in seen { }.
do
  local fresh <close> = assert(spbd.open{world = source .. "/examples/worlds/patrol.world"})
  check(fresh:demo_start(recording) and fresh:drive("turn_by", 26.57) and fresh:advance(), "a commanded turn")
  check(fresh:demo_stop(), "demo_stop after the turn")
  local made, facing = fresh:demo_compile("facing")
  check(made and has(facing, "turn_left until turnedBy(26.57)") and has(facing, "seen {") and
        has(facing, "objectSpotted(target, center)"), "the turn commanded is the guard: " .. tostring(facing))
  os.remove(recording)
end
-- The world put back, and the robot placed;
-- not into the pillar. A drive outside a demonstration is begun, then advanced.
local reset, world = s:reset()
check(reset and has(world, "the world as its file starts it: the robot at (0.00, 0.00, 90)"), "reset: " .. tostring(world))
local begun, drove = s:drive("move_by", 0.3)
check(begun and drove == "move_by(0.3) begun: advancing carries it out\n", "drive begun: " .. tostring(drove))
check(s:advance(), "advance the drive")

local placed, where = s:place(2, 1, 0)
check(placed and has(where, "placed the robot at (2.00, 1.00, 0)"), "place: " .. tostring(where))
local refused, why = s:place(5, 2)
check(not refused and has(why, "does not fit"), "place into the pillar: " .. tostring(why))
ok, err = pcall(s.drive, s, "goto", "x")
check(not ok and has(err, "number expected"), "drive wants numbers: " .. tostring(err))

-- Closing stops everything; a closed session says so.
s:close()
ok, err = pcall(s.time, s)
check(not ok and has(err, "the session is closed"), "a closed session raises: " .. tostring(err))
do
  local scoped <close> = assert(spbd.open{world = source .. "/examples/worlds/patrol.world"})
  scoped:define("task t { forward until movedBy(0.1) }")
end

if failures > 0 then
  io.stderr:write(failures .. " checks failed\n")
  os.exit(1)
end
print("all checks passed")
