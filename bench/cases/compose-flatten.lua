-- Benchmark driver for compose-flatten.sh: generates a composition of about
-- N blocks (and about as many connections) nested DEPTH levels deep, one
-- usc file per level mounted several times, with dataflow schedules at
-- every level; flattens it RUNS times and prints as one line: the best
-- and the first flatten time (ms), the block and connection counts, the
-- peak RSS (kB), the bytes one flatten allocates (kB), and the best times
-- of bd.check and bd.to_json on the flat model (ms).
--   luajit compose-flatten.lua LUA_DIR N DEPTH RUNS
local lua_dir, n, depth, runs = arg[1], tonumber(arg[2]), tonumber(arg[3]), tonumber(arg[4])
package.path = lua_dir .. "/?.lua;" .. package.path
local bd = require("blockdiagram")

-- Systems in a tree of `depth` levels with branching b.
local function systems(b)
	local s, level = 0, 1
	for _ = 1, depth do s = s + level; level = level * b end
	return s
end

local b = 1
while systems(b + 1) <= n / 4 do b = b + 1 end
local k = math.max(1, math.floor(n / systems(b) + 0.5) - 1)

local dir = os.tmpname()
os.remove(dir)
os.execute("mkdir -p " .. dir)
for level = depth, 1, -1 do
	local lines = { "local bd = require('blockdiagram')", "local subs, conns, cfgs = {}, {}, {}" }
	lines[#lines + 1] = "local blocks = { { name = 'trig', type = 'ubx/trig' } }"
	lines[#lines + 1] = "for i = 1, " .. k .. " do"
	lines[#lines + 1] = "  blocks[#blocks + 1] = { name = 'f' .. i, type = 'ubx/math_double' }"
	lines[#lines + 1] = "  cfgs[#cfgs + 1] = { name = 'f' .. i, config = { func = 'sin', mul = i / 4 } }"
	lines[#lines + 1] = "  if i > 1 then conns[#conns + 1] = { src = 'f' .. (i - 1) .. '.y', tgt = 'f' .. i .. '.x' } end"
	lines[#lines + 1] = "end"
	if level < depth then
		lines[#lines + 1] = "for m = 1, " .. b .. " do"
		lines[#lines + 1] = "  subs['m' .. m] = bd.load('level" .. (level + 1) .. ".usc')"
		lines[#lines + 1] = "  conns[#conns + 1] = { src = 'f" .. k .. ".y', tgt = 'm' .. m .. '/f1.x' }"
		lines[#lines + 1] = "  cfgs[#cfgs + 1] = { name = 'm' .. m .. '/f1', config = { mul = 2 } }"
		lines[#lines + 1] = "end"
	end
	lines[#lines + 1] = "return bd.system { imports = { 'stdtypes', 'math_double', 'trig' }, subsystems = subs,"
	lines[#lines + 1] = "  blocks = blocks, configurations = cfgs, connections = conns,"
	lines[#lines + 1] = "  schedules = { { trig = 'trig', plugin = 'dataflow' } } }"
	local f = assert(io.open(dir .. "/level" .. level .. ".usc", "w"))
	f:write(table.concat(lines, "\n"), "\n")
	f:close()
end

-- The first flatten of the process is what a launch pays (nothing
-- compiled yet); the best of the runs is the steady state.
local best, first, flat = math.huge, nil, nil
for _ = 1, runs do
	collectgarbage("collect")
	local t0 = os.clock()
	local diags
	flat, diags = bd.flatten({ dir .. "/level1.usc" })
	local dt = os.clock() - t0
	if not flat then error(diags[#diags].text) end
	first = first or dt
	if dt < best then best = dt end
end

-- Bytes allocated by one flatten (the collector stopped meanwhile).
collectgarbage("collect")
collectgarbage("stop")
local k0 = collectgarbage("count")
flat = bd.flatten({ dir .. "/level1.usc" })
local alloc = collectgarbage("count") - k0
collectgarbage("restart")
os.execute("rm -rf " .. dir)

-- bd.check against the test catalog and bd.to_json, best of the runs.
local catalog = assert(bd.read_catalog(lua_dir .. "/tests/fixtures/catalog.json"))
local check_best, json_best = math.huge, math.huge
for _ = 1, runs do
	collectgarbage("collect")
	local t0 = os.clock()
	local diags = bd.check(flat, catalog)
	local t1 = os.clock()
	bd.to_json(flat)
	local t2 = os.clock()
	if bd.has_errors(diags) then error(diags[1].text) end
	check_best = math.min(check_best, t1 - t0)
	json_best = math.min(json_best, t2 - t1)
end

local peak = 0
for line in io.lines("/proc/self/status") do
	local kb = line:match("^VmHWM:%s*(%d+)")
	if kb then peak = tonumber(kb) end
end
print(string.format("%.3f %.3f %d %d %d %.0f %.3f %.3f", best * 1000, first * 1000, #flat.blocks,
	#flat.connections, peak, alloc, check_best * 1000, json_best * 1000))
