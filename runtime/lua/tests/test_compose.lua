-- Tests of the blockdiagram API beyond the conformance vectors: entry
-- points, options, plugins (Lua and executable), the usc path, positions.
local t = dofile((arg[0]:match("^(.*)/[^/]*$") or ".") .. "/harness.lua")
local bd = require("blockdiagram")
local loader = require("blockdiagram.loader")
local schedule = require("blockdiagram.schedule")

local catalog = assert(bd.read_catalog(t.fixtures .. "/catalog.json"))

local STAGE = [[
local bd = require("blockdiagram")
return bd.system {
  imports = { "stdtypes", "math_double", "trig" },
  blocks = {
    { name = "f", type = "ubx/math_double" },
    { name = "g", type = "ubx/math_double" },
    { name = "trig", type = "ubx/trig" },
  },
  configurations = { { name = "f", config = { func = "sin" } }, { name = "g", config = { func = "cos" } } },
  connections = { { src = "g.y", tgt = "f.x" } },
  schedules = { { trig = "trig", plugin = "PLUGIN", options = { reverse = true } } },
}
]]

-- Flattens files inside dir (paths relative to it); returns flat, diags.
local function flatten_in(dir, files, opts)
	local list = {}
	for i, f in ipairs(files) do list[i] = dir .. "/" .. f end
	return bd.flatten(list, opts)
end

local function first_error(diags)
	for _, d in ipairs(diags) do
		if d.level == "error" then return d.text end
	end
end

local function config_of(flat, name)
	for _, c in ipairs(flat.configurations) do
		if c.name == name then return c end
	end
end

local function chain_names(chain)
	local r = {}
	for i, e in ipairs(chain) do r[i] = e.b end
	return table.concat(r, ",")
end

t.case("path normalization", function()
	t.eq(loader.normalize("./a/../b//c"), "b/c")
	t.eq(loader.normalize("../x/./y"), "../x/y")
	t.eq(loader.normalize("a/../../y"), "../y")
	t.eq(loader.normalize("/a/./b/"), "/a/b")
	t.eq(loader.dir("x.usc"), "")
	t.eq(loader.dir("d/e/x.usc"), "d/e")
end)

t.case("usc files run without io, os, load or debug; globals stay per file", function()
	for _, name in ipairs({ "io", "os", "loadstring", "dofile", "debug", "package", "load" }) do
		local d = t.tree({ ["s.usc"] = "x = " .. name .. "\nassert(x == nil, '" .. name .. " is there')\nreturn bd.system {}" })
		local flat, diags = flatten_in(d, { "s.usc" })
		t.truthy(flat, diags[1] and diags[1].text)
		t.rmtree(d)
	end
	local d = t.tree({ ["s.usc"] = "shared = 1\nlocal sub = bd.load('sub.usc')\nassert(other == nil)\n"
		.. "assert(string.rep('a', 2) == 'aa' and table.concat and math.floor and require('utils').deepcopy)\n"
		.. "return bd.system { subsystems = { s = sub } }",
		["sub.usc"] = "assert(shared == nil, 'globals leak between files')\nother = 2\nreturn bd.system {}" })
	local flat, diags = flatten_in(d, { "s.usc" })
	t.truthy(flat, diags[1] and diags[1].text)
	t.rmtree(d)
end)

t.case("usc files in the runtime get uutils' I/O helpers beside the pure ones", function()
	local d = t.tree({ ["s.usc"] = "local utils = require('utils')\n"
		.. "assert(utils.exec('echo hi') == 'hi' and utils.file_exists('s.usc') ~= nil and utils.fill(1, 2)[2] == 1)\n"
		.. "return bd.system {}" })
	local flat, diags = flatten_in(d, { "s.usc" })
	t.truthy(flat, diags[1] and diags[1].text)
	t.rmtree(d)
end)

t.case("each file has its own string, table and math and its own globals, made when first named", function()
	local d = t.tree({
		["s.usc"] = "string.mine = 1\nlocal n = 0\nfor _ in pairs(math) do n = n + 1 end\n"
			.. "assert(n > 20 and rawequal(math.floor, math.floor))\n"
			.. "local sub = bd.load('sub.usc')\nassert(string.mine == 1)\n"
			.. "table = nil\nassert(table == nil, 'table comes back')\n"
			.. "return bd.system { subsystems = { s = sub, t = bd.load('gone.usc') } }",
		["sub.usc"] = "assert(string.mine == nil, 'libraries leak between files')\n"
			.. "string.mine = 2\nreturn bd.system {}",
		["gone.usc"] = "math = nil\nassert(math == nil, 'math comes back')\nmath = 3\nassert(math == 3)\n"
			.. "ipairs = nil\nassert(ipairs == nil, 'ipairs comes back')\nlocal p = pairs\npairs = 1\n"
			.. "assert(pairs == 1 and type(p) == 'function')\n"
			.. "return bd.system {}" })
	local flat, diags = flatten_in(d, { "s.usc" })
	t.truthy(flat, diags[#diags] and diags[#diags].text)
	t.rmtree(d)
end)

t.case("files as a list or a comma-separated string give the same model", function()
	local d = t.tree({ ["a.usc"] = "return bd.system { imports = { 'x' } }",
		["b.usc"] = "return bd.system { imports = { 'y' } }" })
	local f1 = assert(bd.flatten({ d .. "/a.usc", d .. "/b.usc" }))
	local f2 = assert(bd.flatten(d .. "/a.usc," .. d .. "/b.usc"))
	t.eq(bd.to_json(f1), bd.to_json(f2))
	t.eq(bd.to_json(f1), '{"blocks":{},"configurations":{},"connections":{},"imports":["x","y"],"node_configurations":{},"version":1}\n')
	t.rmtree(d)
end)

t.case("opts.extra systems merge after the files and win", function()
	local d = t.tree({ ["s.usc"] = [[return bd.system {
  blocks = { { name = "trig", type = "ubx/trig" } },
  configurations = { { name = "trig", config = { num_chains = 1 } } } }]] })
	local flat = assert(flatten_in(d, { "s.usc" }, { extra = { {
		imports = { "ptrig" },
		blocks = { { name = "p1", type = "ubx/ptrig" } },
		configurations = { { name = "p1", config = { chain0 = { { b = "#trig" } } } },
			{ name = "trig", config = { num_chains = 2 } } } } } }))
	t.eq(config_of(flat, "trig").config.num_chains, 2)
	t.eq(config_of(flat, "p1").config.chain0[1].b, "#trig")
	t.rmtree(d)
end)

t.case("the same system table mounted twice gives independent copies", function()
	local d = t.tree({ ["s.usc"] = [[
local leaf = bd.system { blocks = { { name = "t", type = "ubx/trig" } },
  configurations = { { name = "t", config = { chain0 = { { b = "#t" } } } } } }
return bd.system { subsystems = { a = leaf, b = leaf } }]] })
	local flat = assert(flatten_in(d, { "s.usc" }))
	t.eq(config_of(flat, "a/t").config.chain0[1].b, "#a/t")
	t.eq(config_of(flat, "b/t").config.chain0[1].b, "#b/t")
	t.rmtree(d)
end)

t.case("bd.load finds files along opts.usc_path and UBX_USC_PATH", function()
	local d = t.tree({ ["main/s.usc"] = "return bd.system { subsystems = { x = bd.load('lib.usc') } }",
		["libdir/lib.usc"] = "return bd.system { blocks = { { name = 't', type = 'ubx/trig' } } }" })
	local flat = assert(bd.flatten({ d .. "/main/s.usc" }, { usc_path = { d .. "/libdir" } }))
	t.eq(flat.blocks[1].name, "x/t")
	local _, diags = bd.flatten({ d .. "/main/s.usc" })
	t.eq(first_error(diags), d .. "/main/s.usc:1: cannot find usc file 'lib.usc' (tried: " .. d .. "/main/lib.usc)")
	local h = io.popen("cd '" .. d .. "' && UBX_USC_PATH=/nonexistent:libdir luajit '" .. t.lua_dir
		.. "/usc-flatten.lua' main/s.usc 2>&1")
	local out = h:read("*a")
	h:close()
	t.eq(out, '{"blocks":[{"from":"x","name":"x/t","type":"ubx/trig"}],"configurations":{},"connections":{},"imports":{},"node_configurations":{},"version":1}\n')
	t.rmtree(d)
end)

t.case("bd.system raises FILE:LINE errors at once", function()
	local ok, err = pcall(bd.system, { blocks = { { name = "x", type = "ubx/trig", typo = 1 } } })
	t.eq(ok, false)
	t.truthy(err.text:match("blocks%[1%]%.typo: unknown key 'typo'$"), err.text)
end)

t.case("werror turns warnings into errors", function()
	local d = t.tree({ ["s.usc"] = [[return bd.system {
  blocks = { { name = "f", type = "ubx/math_double" } },
  configurations = { { name = "f", config = { func = "sin" } }, { name = "f", config = { func = "cos" } } } }]] })
	local flat, diags = flatten_in(d, { "s.usc" })
	t.truthy(flat, "flat without werror")
	t.eq(diags[1].level, "warning")
	flat, diags = flatten_in(d, { "s.usc" }, { werror = true })
	t.eq(flat, nil)
	t.eq(diags[1].level, "error")
	-- at the second entry (the one whose key is dropped)
	t.eq(diags[1].text, d .. "/s.usc:3: configuration key 'func' of block 'f' is set twice in one system; the first wins")
	t.rmtree(d)
end)

t.case("positions and bd.locate name the declaring file and line", function()
	local d = t.tree({ ["sub.usc"] = "return bd.system {\n  imports = { 'math_double' },\n  blocks = {\n    { name = 'f', type = 'ubx/math_double' } },\n  configurations = { { name = 'f', config = { func = 'sin' } } },\n  connections = { { src = 'f.y', tgt = 'f.x' } } }\n",
		["s.usc"] = "return bd.system {\n subsystems = { s = bd.load('sub.usc') },\n configurations = {\n  { name = 's/f', config = { mul = 2 } } } }\n" })
	local flat = assert(flatten_in(d, { "s.usc" }))
	t.eq(bd.locate(flat, "block", "s/f"), d .. "/sub.usc:4")
	t.eq(bd.locate(flat, "configuration", "s/f", "mul"), d .. "/s.usc:4")
	-- a value at its configuration entry, not at the block's declaration
	t.eq(bd.locate(flat, "configuration", "s/f", "func"), d .. "/sub.usc:5")
	t.eq(bd.locate(flat, "connection", "s/f.y", "s/f.x"), d .. "/sub.usc:6")
	t.eq(bd.locate(flat, "import", "math_double"), d .. "/sub.usc:2")
	t.eq(bd.locate(flat, "block", "nope"), nil)
	t.eq(bd.position(flat.blocks[1]).file, d .. "/sub.usc")
	t.rmtree(d)
end)

t.case("the line rule gives the same lines for many anchors of one file (searched, then indexed)", function()
	local diag = require("blockdiagram.diag")
	local lines = { "local bd = require('blockdiagram')", "return bd.system {", "  blocks = {" }
	for i = 1, 60 do
		lines[#lines + 1] = string.format(i % 2 == 0 and "    { name = 'b%d', type = \"t\" }," or "    { name = \"b%d\", type = 't' },", i)
	end
	lines[#lines + 1] = "  }, -- \"b1\" again, and \"\"" 
	lines[#lines + 1] = "}"
	local text = table.concat(lines, "\n") .. "\n"
	local d = t.tree({ ["s.usc"] = text })
	local function plain(anchor)
		local i = anchor and (text:find('"' .. anchor .. '"', 1, true) or text:find("'" .. anchor .. "'", 1, true))
		i = i or text:find("bd.system", 1, true)
		local n = 1
		for _ in text:sub(1, i - 1):gmatch("\n") do n = n + 1 end
		return n
	end
	diag.reset()
	for round = 1, 2 do
		for i = 60, 1, -1 do t.eq(diag.line_of(d .. "/s.usc", "b" .. i), plain("b" .. i), "b" .. i) end
		for _, a in ipairs({ "t", "", "nope", "blockdiagram", " },\n    { name = " }) do
			t.eq(diag.line_of(d .. "/s.usc", a), plain(a), a)
		end
		t.eq(diag.line_of(d .. "/s.usc", nil), 2)
	end
	diag.reset()
	t.rmtree(d)
end)

t.case("a block list declared in two files has the position of each file", function()
	local d = t.tree({
		["a.usc"] = "local sub = bd.load('b.usc')\nreturn bd.system {\n  subsystems = { s = sub },\n"
			.. "  -- also here: \"x\"\n  blocks = sub.blocks,\n}\n",
		["b.usc"] = "return bd.system {\n\n  blocks = { { name = 'x', type = 'ubx/math_double' } },\n}\n" })
	local flat = flatten_in(d, { "a.usc" })
	t.eq(bd.locate(flat, "block", "x"), d .. "/a.usc:4")
	t.eq(bd.locate(flat, "block", "s/x"), d .. "/b.usc:3")
	t.rmtree(d)
end)

t.case("removal: a remaining #ref that is not a chain entry is an error", function()
	local d = t.tree({ ["s.usc"] = [[return bd.system {
  blocks = { { name = "a", type = "ubx/trig" }, { name = "b", type = "ubx/trig" } },
  configurations = { { name = "a", config = { tstats_profile_path = "#b" } } },
  remove = { blocks = { "b" } } }]] })
	local _, diags = flatten_in(d, { "s.usc" })
	t.eq(first_error(diags), d .. "/s.usc:3: block 'b' was removed at " .. d .. "/s.usc:4 but is still referenced here")
	t.rmtree(d)
end)

t.case("schedules: an explicit chain0 at the same level wins, with a warning", function()
	local d = t.tree({ ["s.usc"] = (STAGE:gsub("PLUGIN", "dataflow"):gsub('{ name = "g", config = { func = "cos" } } }',
		'{ name = "g", config = { func = "cos" } }, { name = "trig", config = { chain0 = { { b = "#f" } } } } }')) })
	local flat, diags = flatten_in(d, { "s.usc" })
	t.eq(chain_names(config_of(flat, "trig").config.chain0), "#f")
	t.eq(diags[1].msg, "configuration key 'chain0' of block 'trig' is set twice in one system; the first wins")
	t.rmtree(d)
end)

t.case("schedules: a subsystem with several trigs must be listed", function()
	local d = t.tree({ ["sub.usc"] = "return bd.system { blocks = { { name = 't1', type = 'ubx/trig' }, { name = 't2', type = 'ubx/trig' } } }",
		["s.usc"] = "return bd.system { subsystems = { s = bd.load('sub.usc') }, blocks = { { name = 'trig', type = 'ubx/trig' } },\n schedules = { { trig = 'trig', plugin = 'dataflow' } } }" })
	local _, diags = flatten_in(d, { "s.usc" })
	t.eq(first_error(diags), d .. "/s.usc:2: schedule of 'trig': subsystem 's' has several ubx/trig at its top level; list the blocks to schedule in 'blocks'")
	t.rmtree(d)
end)

t.case("dataflow: Kahn order, byte-order ties, cycles broken with warnings", function()
	local warned = {}
	local chain = schedule.dataflow({ "b", "a", "c", "B" }, { { "c", "a" }, { "a", "b" }, { "b", "a" } },
		function(x, y) warned[#warned + 1] = x .. "->" .. y end)
	t.eq(chain_names(chain), "#B,#c,#a,#b")
	t.eq(table.concat(warned, ","), "b->a")
	t.eq(chain[1].num_steps, 1)
	t.eq(#schedule.dataflow({}, {}, error), 0)
end)

t.case("dataflow across mounts: an edge counts where the mount paths of its ends part", function()
	local leaf = [[
local bd = require("blockdiagram")
return bd.system {
  blocks = { { name = "f", type = "ubx/math_double" }, { name = "g", type = "ubx/math_double" },
    { name = "trig", type = "ubx/trig" } },
  connections = { { src = "g.y", tgt = "f.x" } },
  schedules = { { trig = "trig", plugin = "dataflow" } },
}
]]
	local mid = [[
local bd = require("blockdiagram")
return bd.system {
  subsystems = { x = bd.load("leaf.usc"), x1 = bd.load("leaf.usc") },
  blocks = { { name = "h", type = "ubx/math_double" }, { name = "trig", type = "ubx/trig" } },
  connections = { { src = "x1/f.y", tgt = "x/g.x" } },
  schedules = { { trig = "trig", plugin = "dataflow" } },
}
]]
	-- m/x/f -> m/h is declared at the root but orders m's schedule; m1/x
	-- and m/x1 part at the root ("m" is a prefix of "m1", not its parent).
	local root = [[
local bd = require("blockdiagram")
return bd.system {
  subsystems = { m = bd.load("mid.usc"), m1 = bd.load("mid.usc") },
  blocks = { { name = "r", type = "ubx/math_double" }, { name = "trig", type = "ubx/trig" } },
  connections = { { src = "m1/x/f.y", tgt = "m/x1/g.x" }, { src = "r.y", tgt = "m1/h.x" },
    { src = "m/x/f.y", tgt = "m/h.x" } },
  schedules = { { trig = "trig", plugin = "dataflow" } },
}
]]
	local dir = t.tree({ ["leaf.usc"] = leaf, ["mid.usc"] = mid, ["root.usc"] = root })
	local flat, diags = flatten_in(dir, { "root.usc" })
	t.rmtree(dir)
	t.truthy(flat, first_error(diags))
	local function chain(name) return chain_names(config_of(flat, name).config.chain0) end
	t.eq(chain("trig"), "#r,#m1/trig,#m/trig")
	t.eq(chain("m/trig"), "#m/x1/trig,#m/x/trig,#m/h")
	t.eq(chain("m1/trig"), "#m1/h,#m1/x1/trig,#m1/x/trig")
	t.eq(chain("m/x1/trig"), "#m/x1/g,#m/x1/f")
end)

t.case("a Lua plugin on the plugin path gets the flat model and the request", function()
	local d = t.tree({ ["s.usc"] = STAGE:gsub("PLUGIN", "revplan"),
		["plugins/revplan.lua"] = [[
return { schedule = function(system, request)
  assert(request.trig == "trig" and request.options.reverse == true and request.from == "")
  local chain = {}
  for i = #system.blocks, 1, -1 do
    local b = system.blocks[i]
    if b.type ~= "ubx/trig" then chain[#chain + 1] = { b = "#" .. b.name, num_steps = 1 } end
  end
  return { chain0 = chain }
end }]] })
	local flat, diags = flatten_in(d, { "s.usc" }, { plugin_path = { d .. "/plugins" } })
	t.truthy(flat, diags[1] and diags[1].text)
	t.eq(chain_names(config_of(flat, "trig").config.chain0), "#g,#f")
	t.rmtree(d)
end)

-- An executable plugin whose body is `script` (a shell script).
local function exec_plugin(script, opts)
	local d = t.tree({ ["s.usc"] = STAGE:gsub("PLUGIN", "extplan"), ["plugins/extplan"] = "#!/bin/sh\n" .. script })
	os.execute("chmod +x '" .. d .. "/plugins/extplan'")
	opts = opts or {}
	opts.plugin_path = { d .. "/plugins" }
	local flat, diags = flatten_in(d, { "s.usc" }, opts)
	t.rmtree(d)
	return flat, diags, d
end

t.case("an executable plugin speaks JSON on stdin and stdout", function()
	local flat, diags = exec_plugin([[
input=$(cat)
case "$input" in
  *'"request":{"from":"","options":{"reverse":true},"plugin":"extplan","trig":"trig"}'*) ;;
  *) exit 7 ;;
esac
case "$input" in *'"system":{"blocks":['*) ;; *) exit 8 ;; esac
echo '{ "chain0": [ { "b": "#f", "num_steps": 2 }, { "b": "#g" } ] }'
]])
	t.truthy(flat, diags[1] and diags[1].text)
	t.eq(bd.to_json(config_of(flat, "trig").config), '{"chain0":[{"b":"#f","num_steps":2},{"b":"#g"}]}\n')
end)

t.case("executable plugin failures name the plugin", function()
	local cases = {
		{ "cat >/dev/null; echo 'not json'", "schedule plugin 'extplan' answered invalid JSON: line 1 column 1: unexpected character" },
		{ "cat >/dev/null; exit 3", "schedule plugin 'extplan' failed (exit status 3)" },
		{ "cat >/dev/null; echo '{\"chain0\":[{\"b\":\"#zz\"}]}'", "schedule plugin 'extplan' answered an invalid schedule: chain0[0].b: unknown block 'zz'" },
		{ "cat >/dev/null; echo '{\"plan\":[]}'", "schedule plugin 'extplan' answered an invalid schedule: unexpected key 'plan'" },
		{ "cat >/dev/null; echo '[1]'", "schedule plugin 'extplan' answered an invalid schedule: expected an object of chains" },
		{ "exec sleep 5", "schedule plugin 'extplan' timed out after 1 s", { plugin_timeout = 1 } },
	}
	for _, c in ipairs(cases) do
		local flat, diags = exec_plugin(c[1], c[3])
		t.eq(flat, nil, c[1])
		t.eq(diags[#diags].msg, c[2], c[1])
	end
end)

t.case("a missing plugin lists the plugin path", function()
	local d = t.tree({ ["s.usc"] = STAGE:gsub("PLUGIN", "nowhere") })
	local _, diags = flatten_in(d, { "s.usc" }, { plugin_path = { "/p1", "/p2" } })
	t.truthy(diags[#diags].msg:match("^schedule plugin 'nowhere' not found %(plugin path: /p1:/p2"), diags[#diags].msg)
	t.rmtree(d)
end)

-- The diagnostics of bd.check but its "stepped by no trigger" warnings
-- (the systems of these cases have no trigger; the vectors test those).
local function check_stepped(flat, cat, opts)
	local out = {}
	for _, x in ipairs(bd.check(flat, cat, opts)) do
		if not x.msg:find(") is stepped by no trigger: ", 1, true) then out[#out + 1] = x end
	end
	return out
end

t.case("bd.check: unconnected ports on request, werror", function()
	local d = t.tree({ ["s.usc"] = [[return bd.system { imports = { "stdtypes", "math_double" },
  blocks = { { name = "f", type = "ubx/math_double" } },
  configurations = { { name = "f", config = { func = "sin" } } } }]] })
	local flat = assert(flatten_in(d, { "s.usc" }))
	t.eq(#check_stepped(flat, catalog), 0)
	local diags = check_stepped(flat, catalog, { checks = { unconn_inports = true, unconn_outports = true } })
	t.eq(#diags, 2)
	t.eq(diags[1].text, d .. "/s.usc:2: warning: block 'f' (ubx/math_double): input port 'x' is not connected")
	t.eq(diags[2].msg, "block 'f' (ubx/math_double): output port 'y' is not connected")
	diags = check_stepped(flat, catalog, { werror = true, checks = { unconn_inports = true } })
	t.eq(diags[1].level, "error")
	t.rmtree(d)
end)

t.case("file configs: the path rule (the same cases as shared-schema's fileConfigs.test.ts)", function()
	local join = require("blockdiagram.file_configs").join
	t.eq(join("lib/arm.usc", "models/a.urdf"), "lib/models/a.urdf")
	t.eq(join("arm.usc", "./models/../a.urdf"), "a.urdf")
	t.eq(join("../lib/arm.usc", "../m.urdf"), "../m.urdf")
	t.eq(join("/opt/lib/arm.usc", "m.urdf"), "/opt/lib/m.urdf")
	t.eq(join("/arm.usc", "../../m.urdf"), "/m.urdf")
	t.eq(join("a//b/./c.usc", "m//x.urdf"), "a/b/m/x.urdf")
end)

t.case("diagnostics carry their subject and code as data", function()
	local d = t.tree({ ["s.usc"] = [[return bd.system { imports = { "stdtypes", "random", "math_double" },
  blocks = { { name = "r", type = "ubx/random" }, { name = "f", type = "ubx/math_double" } },
  configurations = { { name = "r", config = { maxx = 1 } }, { name = "f", config = { func = 3 } } },
  connections = { { src = "r.rnd", tgt = "f.x" } } }]] })
	local flat = assert(flatten_in(d, { "s.usc" }))
	local got = {}
	for _, x in ipairs(bd.check(flat, catalog)) do
		local s = x.subject
		local c = s.connection
		got[#got + 1] = x.code .. " " .. tostring(s.block) .. " " .. tostring(s.key)
			.. (c and (" " .. tostring(c.src) .. "->" .. tostring(c.tgt)) or "")
	end
	t.eq(table.concat(got, "\n"), table.concat({
		"config-value f func",
		"unknown-config r maxx",
		"required-config r min_max_config",
		"port-mismatch nil nil r.rnd->f.x",
		"unstepped-block f nil",
		"unstepped-block r nil",
	}, "\n"))
	-- a flattening error: the removed connection, by its ends (an absent end is JSON null)
	local e = t.tree({ ["s.usc"] = [[return bd.system { imports = { "stdtypes", "math_double" },
  blocks = { { name = "f", type = "ubx/math_double" } },
  remove = { connections = { { src = "f.y" } } } }]] })
	local _, diags = flatten_in(e, { "s.usc" })
	local x = diags[#diags]
	t.eq(x.code, "remove-missing")
	t.eq(x.subject.connection.src, "f.y")
	t.eq(x.subject.connection.tgt, require("blockdiagram.json_write").null)
	t.rmtree(d)
	t.rmtree(e)
end)

t.case("bd.check: a block type of a module that is not imported (full catalog only)", function()
	local d = t.tree({ ["s.usc"] = [[return bd.system {
  imports = { "stdtypes" },
  blocks = { { name = "f", type = "ubx/math_double" } },
  configurations = { { name = "f", config = { func = "sin" } } } }]] })
	local flat = assert(flatten_in(d, { "s.usc" }))
	local diags = check_stepped(flat, catalog)
	t.eq(#diags, 1)
	t.eq(diags[1].text, d .. "/s.usc:3: block 'f' (ubx/math_double): module 'math_double' is not imported")
	t.rmtree(d)
end)

t.case("bd.check: node configuration types, lengths, required configs", function()
	local d = t.tree({ ["s.usc"] = [[return bd.system { imports = { "stdtypes", "random", "pid" },
  blocks = { { name = "r", type = "ubx/random" }, { name = "p", type = "ubx/pid" }, { name = "q", type = "ubx/random" } },
  node_configurations = { lim = { type = "struct ptrig_period", config = { sec = 1 } } },
  configurations = { { name = "r", config = { min_max_config = "&lim" } },
    { name = "p", config = { data_len = 2, Kp = { 1, 2, 3 } } } } }]] })
	local flat = assert(flatten_in(d, { "s.usc" }))
	local diags = check_stepped(flat, catalog)
	local msgs = {}
	for i, x in ipairs(diags) do msgs[i] = x.msg end
	t.eq(table.concat(msgs, "\n"), table.concat({
		"block 'p' (ubx/pid): config 'Kp': at most 2 values, got 3",
		"block 'q' (ubx/random): required config 'min_max_config' is not set",
		"block 'r' (ubx/random): config 'min_max_config': node configuration '&lim' is of type 'struct ptrig_period', expected 'struct random_config'",
	}, "\n"))
	t.rmtree(d)
end)

t.case("bd.check: a node configuration as a shaping config (length, type, count)", function()
	local d = t.tree({ ["s.usc"] = [[return bd.system { imports = { "stdtypes", "cconst", "math_double", "trig" },
  blocks = { { name = "c", type = "ubx/cconst" }, { name = "f", type = "ubx/math_double" },
    { name = "g", type = "ubx/math_double" }, { name = "t", type = "ubx/trig" } },
  node_configurations = { len = { type = "long", config = 3 }, elem = { type = "char", config = "double" },
    n = { type = "int", config = 2 } },
  configurations = { { name = "c", config = { type_name = "&elem", data_len = "&len", value = { 1, 2, 3 } } },
    { name = "f", config = { func = "sin", data_len = "&len", mul = { 1, 2, 3, 4 } } },
    { name = "g", config = { func = "cos", data_len = "&len" } },
    { name = "t", config = { num_chains = "&n", chain1 = { { b = "#g", num_steps = 1 } } } } },
  connections = { { src = "c.out", tgt = "f.x" }, { src = "f.y", tgt = "g.x" } } }]] })
	local flat = assert(flatten_in(d, { "s.usc" }))
	local function msgs(diags)
		local out = {}
		for i, x in ipairs(diags) do out[i] = x.msg end
		return table.concat(out, "\n")
	end
	-- mul is bounded by the resolved length; the ports are double[3] on both ends; chain1 exists
	t.eq(msgs(check_stepped(flat, catalog, { checks = { unconn_outports = true } })), table.concat({
		"block 'f' (ubx/math_double): config 'mul': at most 3 values, got 4",
		"block 'g' (ubx/math_double): output port 'y' is not connected",
		"block 't' (ubx/trig): output port 'tstats' is not connected",
	}, "\n"))
	-- a node configuration of another type: the error at the key, nothing of what it shapes
	flat.node_configurations.len.type = "int"
	flat.node_configurations.elem.type = "struct ptrig_period"
	t.eq(msgs(check_stepped(flat, catalog)), table.concat({
		"block 'c' (ubx/cconst): config 'data_len': node configuration '&len' is of type 'int', expected 'long'",
		"block 'c' (ubx/cconst): config 'type_name': node configuration '&elem' is of type 'struct ptrig_period', expected 'char'",
		"block 'f' (ubx/math_double): config 'data_len': node configuration '&len' is of type 'int', expected 'long'",
		"block 'g' (ubx/math_double): config 'data_len': node configuration '&len' is of type 'int', expected 'long'",
	}, "\n"))
	t.rmtree(d)
end)

t.case("bd.check: trigger chains nested and cyclic far deeper than a recursion could go", function()
	local n = 20000
	local flat = { version = 1, imports = { "stdtypes", "trig", "pid" }, blocks = {}, node_configurations = {},
		configurations = {}, connections = {} }
	for i = 0, n - 1 do
		flat.blocks[i + 1] = { name = "t" .. i, type = "ubx/trig", from = "" }
		flat.configurations[i + 1] = { name = "t" .. i, config = { chain0 = { { b = "#" .. (i + 1 < n and ("t" .. (i + 1)) or "x") } } } }
	end
	flat.blocks[n + 1] = { name = "x", type = "ubx/pid", from = "" }
	t.eq(#bd.check(flat, catalog), 0)
	flat.configurations[n].config.chain0[2] = { b = "#t0" }
	local diags = bd.check(flat, catalog)
	t.eq(#diags, 1)
	-- the text of a long cycle stays short
	t.eq(diags[1].msg, "block 't19999' (ubx/trig): chain0 steps 't0': trigger cycle t0 -> t1 -> t2 -> (19995 more) -> t19998 -> t19999 -> t0")
end)

t.case("a config value with several problems: the first in key order is named, nested or not", function()
	local d = t.tree({ ["s.usc"] = 'return bd.system { blocks = { { name = "f", type = "ubx/math_double" } },\n'
		.. '  configurations = { { name = "f", config = { z = 0/0, m = { { q = "#bad ref" }, 2 }, a = { b = true, c = 1/0 } } } } }\n' })
	local flat, diags = flatten_in(d, { "s.usc" })
	t.eq(flat, nil, "flat")
	t.truthy(first_error(diags):find("configurations[1].config.a.c: invalid number (NaN or infinity)", 1, true), first_error(diags))
	t.rmtree(d)
end)

t.finish()
