-- Validation of one system table (Lua or JSON origin) and its normalized
-- form: the records flattening works on (composition-rules.md section 2).
local diag = require("blockdiagram.diag")
local json_write = require("blockdiagram.json_write")
local sorted_keys = require("utils").sorted_keys

local M = {}

M.NAME = "^[A-Za-z_][A-Za-z0-9_-]*$"

local SYSTEM_KEYS = { imports = true, subsystems = true, blocks = true,
	node_configurations = true, configurations = true, connections = true,
	remove = true, schedules = true }

-- The hidden description of a system made by bd.system / bd.load: stored in
-- its metatable so that utils.deepcopy keeps it.
function M.info(t)
	local mt = getmetatable(t)
	return type(mt) == "table" and rawget(mt, "__usc") or nil
end

function M.mark(t, info)
	return setmetatable(t, { __usc = info })
end

-- True when r is a valid block reference: names joined by "/" (each name
-- starts with a letter or "_"; no empty name).
function M.valid_ref(r)
	return type(r) == "string" and r:find("^[A-Za-z_][A-Za-z0-9_/-]*$") ~= nil
		and not r:find("/[^A-Za-z_]") and r:sub(-1) ~= "/"
end

-- Splits a port reference "B.p" into B, p; an iblock end "B" gives B, nil.
-- Returns nil when invalid.
function M.split_end(r)
	if type(r) ~= "string" then return nil end
	local b, p = r:match("^([^.]*)%.(.*)$")
	if not b then b = r end
	if not M.valid_ref(b) then return nil end
	if p and not p:match(M.NAME) then return nil end
	return b, p
end

-- The fqn of `name` declared at mount path `path`.
function M.join(path, name)
	if path == "" then return name end
	return path .. "/" .. name
end

-- A value's type name in messages ("null" for JSON null).
local function typename(v)
	if v == json_write.null then return "null" end
	return type(v)
end

-- Context of one validation: ctx.file, ctx.json (bool), ctx.jbase.
-- Item paths are strings: Lua style "blocks[2].typ" (1-based) or JSON
-- "$.blocks[1].typ" (0-based).
local function key_path(ctx, path, k)
	if type(k) == "number" then
		return path .. "[" .. (ctx.json and k - 1 or k) .. "]"
	end
	if path == "" then return k end
	return path .. "." .. k
end

-- Raises the validation error `problem` at item `path` (rules section 2).
local function fail(ctx, anchor, path, problem)
	if ctx.json then diag.raise(diag.pos(ctx.file, nil, path), problem) end
	diag.raise(diag.pos(ctx.file, anchor), path .. ": " .. problem)
end

-- Whether v is a list (keys 1..n) or empty.
local function is_list(v)
	return type(v) == "table" and json_write.table_kind(v) ~= nil
		and (next(v) == nil or json_write.table_kind(v) == "array")
end

-- Raises "expected WHAT, got T" unless v is `what`.
local function expect(ctx, anchor, path, v, what)
	local ok
	if what == "a string" then ok = type(v) == "string"
	elseif what == "a table" then ok = type(v) == "table" and v ~= json_write.null
	elseif what == "a list" then ok = v ~= json_write.null and is_list(v)
	elseif what == "a number" then ok = type(v) == "number" end
	if not ok then
		fail(ctx, anchor, path, "expected " .. what .. ", got " .. typename(v))
	end
end

-- Raises "unknown key" for the first key (byte order) not in `allowed`.
local function check_keys(ctx, anchor, path, t, allowed)
	local bad = {}
	for k in pairs(t) do
		if not allowed[k] then bad[#bad + 1] = tostring(k) end
	end
	if #bad > 0 then
		table.sort(bad)
		fail(ctx, anchor, key_path(ctx, path, bad[1]), "unknown key '" .. bad[1] .. "'")
	end
end

-- Checks that element v at path is a table with only the allowed keys
-- and every key of the list `required`.
local function element(ctx, anchor, path, v, allowed, required)
	expect(ctx, anchor, path, v, "a table")
	check_keys(ctx, anchor, path, v, allowed)
	for _, k in ipairs(required) do
		if v[k] == nil then fail(ctx, anchor, path, "missing key '" .. k .. "'") end
	end
end

-- Checks a config value (and everything inside it): strings, booleans,
-- finite numbers, list or string-keyed tables. Also checks the syntax of
-- "#ref" strings.
local function check_value(ctx, anchor, path, v)
	local t = typename(v)
	if t == "string" then
		if v:sub(1, 1) == "#" and not M.valid_ref(v:sub(2)) then
			fail(ctx, v, path, "invalid block reference '" .. v .. "'")
		end
	elseif t == "number" then
		if v ~= v or v == math.huge or v == -math.huge then
			fail(ctx, anchor, path, "invalid number (NaN or infinity)")
		end
	elseif t == "table" then
		local kind = json_write.table_kind(v)
		if not kind then
			fail(ctx, anchor, path, "invalid value: a table must be a list (keys 1..n) or have only string keys")
		end
		if kind == "array" then
			for i = 1, #v do check_value(ctx, anchor, key_path(ctx, path, i), v[i]) end
		else
			for _, k in ipairs(sorted_keys(v)) do check_value(ctx, anchor, key_path(ctx, path, k), v[k]) end
		end
	elseif t ~= "boolean" then
		fail(ctx, anchor, path, "invalid value of type " .. t)
	end
end

-- Checks a config/options table: valid values, string keys only.
local function check_config_table(ctx, anchor, path, v)
	expect(ctx, anchor, path, v, "a table")
	check_value(ctx, anchor, path, v)
	if json_write.table_kind(v) ~= "object" then
		fail(ctx, anchor, path, "expected a table with string keys, got a list")
	end
end

-- Checks a list of strings, calling check(s, path) on each when given.
local function list_of_strings(ctx, anchor, path, v, check)
	expect(ctx, anchor, path, v, "a list")
	for i = 1, #v do
		local p = key_path(ctx, path, i)
		expect(ctx, type(v[i]) == "string" and v[i] or anchor, p, v[i], "a string")
		if check then check(v[i], p) end
	end
end

-- Normalizes the system table t declared in ctx.file (validating it).
-- ctx: { file, json, jbase ("$" or "$.subsystems.x"), lbase ("" or
-- "subsystems.x"), shallow (don't descend into marked subsystems) }.
-- Returns the record used by flattening; raises an error diagnostic.
function M.normalize(t, ctx)
	local base = ctx.json and ctx.jbase or ctx.lbase
	local function pos(anchor, jpath)
		return diag.pos(ctx.file, anchor, ctx.json and jpath or nil)
	end
	local function ref_check(anchor, p, r)
		if not M.valid_ref(r) then fail(ctx, anchor, p, "invalid block reference '" .. r .. "'") end
	end
	local function end_check(anchor, p, r)
		expect(ctx, anchor, p, r, "a string")
		if not M.split_end(r) then
			fail(ctx, anchor, p, "invalid port reference '" .. r .. "' (expected BLOCK.PORT or BLOCK)")
		end
	end

	if type(t) ~= "table" or t == json_write.null then
		fail(ctx, nil, base == "" and "system" or base, "expected a system, got " .. typename(t))
	end
	check_keys(ctx, nil, base, t, SYSTEM_KEYS)
	local S = { file = ctx.file, imports = {}, blocks = {}, node_configs = {}, configs = {},
		connections = {}, named = {}, unnamed = {}, removes = { blocks = {}, connections = {},
		configurations = {} }, schedules = {}, dups = {} }

	if t.imports ~= nil then
		local p = key_path(ctx, base, "imports")
		list_of_strings(ctx, nil, p, t.imports)
		for i, v in ipairs(t.imports) do
			S.imports[i] = { name = v, pos = pos(v, key_path(ctx, p, i)) }
		end
	end

	local NAME_ERR = "' (expected [A-Za-z_][A-Za-z0-9_-]*)"

	-- Calls fn(element, path, anchor, index) for each element of the list
	-- at key `key` of table `tbl` (item path `at`), once it is checked to be
	-- a table with only `allowed` keys and the `required` ones.
	local function each_element(tbl, at, key, anchor_of, allowed, required, fn)
		if tbl[key] == nil then return end
		local p = key_path(ctx, at, key)
		expect(ctx, nil, p, tbl[key], "a list")
		for i, e in ipairs(tbl[key]) do
			local ep = key_path(ctx, p, i)
			local anchor = type(e) == "table" and anchor_of(e) or nil
			element(ctx, anchor, ep, e, allowed, required)
			fn(e, ep, anchor, i)
		end
	end
	local function by_name(e) return type(e.name) == "string" and e.name or nil end
	local function by_ends(e)
		return type(e.src) == "string" and e.src or type(e.tgt) == "string" and e.tgt or nil
	end
	-- The ends of a connection (declared or to remove); returns its position.
	local function check_ends(c, cp, anchor)
		if c.src == nil and c.tgt == nil then fail(ctx, anchor, cp, "a connection needs 'src' or 'tgt'") end
		if c.src ~= nil then end_check(anchor, key_path(ctx, cp, "src"), c.src) end
		if c.tgt ~= nil then end_check(anchor, key_path(ctx, cp, "tgt"), c.tgt) end
		return pos(anchor, key_path(ctx, cp, c.src ~= nil and "src" or "tgt"))
	end

	local seen_blocks = {}
	each_element(t, base, "blocks", by_name, { name = true, type = true }, { "name", "type" },
		function(b, bp, anchor, i)
			expect(ctx, anchor, key_path(ctx, bp, "name"), b.name, "a string")
			expect(ctx, anchor, key_path(ctx, bp, "type"), b.type, "a string")
			if not b.name:match(M.NAME) then
				fail(ctx, anchor, key_path(ctx, bp, "name"), "invalid name '" .. b.name .. NAME_ERR)
			end
			if seen_blocks[b.name] then fail(ctx, anchor, bp, "duplicate block '" .. b.name .. "'") end
			seen_blocks[b.name] = true
			S.blocks[i] = { name = b.name, type = b.type, pos = pos(b.name, key_path(ctx, bp, "name")) }
		end)

	if t.node_configurations ~= nil then
		local p = key_path(ctx, base, "node_configurations")
		expect(ctx, nil, p, t.node_configurations, "a table")
		if json_write.table_kind(t.node_configurations) ~= "object" then
			fail(ctx, nil, p, "expected a table with string keys, got a list")
		end
		for _, name in ipairs(sorted_keys(t.node_configurations)) do
			local nc = t.node_configurations[name]
			local np = key_path(ctx, p, name)
			if not name:match(M.NAME) then
				fail(ctx, name, np, "invalid name '" .. name .. NAME_ERR)
			end
			element(ctx, name, np, nc, { type = true, config = true }, { "type", "config" })
			expect(ctx, name, key_path(ctx, np, "type"), nc.type, "a string")
			check_value(ctx, name, key_path(ctx, np, "config"), nc.config)
			S.node_configs[#S.node_configs + 1] = { name = name, type = nc.type, config = nc.config,
				pos = pos(name, np) }
		end
	end

	local seen_keys = {}
	each_element(t, base, "configurations", by_name, { name = true, config = true }, { "name", "config" },
		function(c, cp, anchor)
			expect(ctx, anchor, key_path(ctx, cp, "name"), c.name, "a string")
			ref_check(anchor, key_path(ctx, cp, "name"), c.name)
			check_config_table(ctx, anchor, key_path(ctx, cp, "config"), c.config)
			local entry = { ref = c.name, values = {}, pos = pos(c.name, key_path(ctx, cp, "name")) }
			seen_keys[c.name] = seen_keys[c.name] or {}
			for _, k in ipairs(sorted_keys(c.config)) do
				if seen_keys[c.name][k] then
					S.dups[#S.dups + 1] = { ref = c.name, key = k, pos = entry.pos }
				else
					seen_keys[c.name][k] = true
					entry.values[k] = c.config[k]
				end
			end
			S.configs[#S.configs + 1] = entry
		end)

	each_element(t, base, "connections", by_ends, { src = true, tgt = true, type = true, config = true }, {},
		function(c, cp, anchor, i)
			local at = check_ends(c, cp, anchor)
			if c.type ~= nil then expect(ctx, anchor, key_path(ctx, cp, "type"), c.type, "a string") end
			if (c.src == nil or c.tgt == nil) and c.type == nil then
				fail(ctx, anchor, cp, "a connection with one end needs a 'type'")
			end
			if c.config ~= nil then check_config_table(ctx, anchor, key_path(ctx, cp, "config"), c.config) end
			S.connections[i] = { src = c.src, tgt = c.tgt, type = c.type, config = c.config, pos = at }
		end)

	if t.remove ~= nil then
		local p = key_path(ctx, base, "remove")
		expect(ctx, nil, p, t.remove, "a table")
		check_keys(ctx, nil, p, t.remove, { blocks = true, connections = true, configurations = true })
		local r = t.remove
		if r.blocks ~= nil then
			local bp = key_path(ctx, p, "blocks")
			list_of_strings(ctx, nil, bp, r.blocks, function(v, ip) ref_check(v, ip, v) end)
			for i, v in ipairs(r.blocks) do
				S.removes.blocks[i] = { ref = v, pos = pos(v, key_path(ctx, bp, i)) }
			end
		end
		each_element(r, p, "connections", by_ends, { src = true, tgt = true }, {}, function(c, cp, anchor, i)
			S.removes.connections[i] = { src = c.src, tgt = c.tgt, pos = check_ends(c, cp, anchor) }
		end)
		each_element(r, p, "configurations", by_name, { name = true, keys = true }, { "name" },
			function(c, cp, anchor, i)
				expect(ctx, anchor, key_path(ctx, cp, "name"), c.name, "a string")
				ref_check(anchor, key_path(ctx, cp, "name"), c.name)
				if c.keys ~= nil then list_of_strings(ctx, anchor, key_path(ctx, cp, "keys"), c.keys) end
				S.removes.configurations[i] = { ref = c.name, keys = c.keys,
					pos = pos(c.name, key_path(ctx, cp, "name")) }
			end)
	end

	each_element(t, base, "schedules", function(e) return type(e.trig) == "string" and e.trig or nil end,
		{ trig = true, plugin = true, blocks = true, options = true }, { "trig", "plugin" },
		function(sc, sp, anchor, i)
			expect(ctx, anchor, key_path(ctx, sp, "trig"), sc.trig, "a string")
			ref_check(anchor, key_path(ctx, sp, "trig"), sc.trig)
			expect(ctx, anchor, key_path(ctx, sp, "plugin"), sc.plugin, "a string")
			if sc.blocks ~= nil then
				list_of_strings(ctx, anchor, key_path(ctx, sp, "blocks"), sc.blocks,
					function(v, ip) ref_check(anchor, ip, v) end)
			end
			if sc.options ~= nil then check_config_table(ctx, anchor, key_path(ctx, sp, "options"), sc.options) end
			S.schedules[i] = { trig = sc.trig, plugin = sc.plugin, blocks = sc.blocks, options = sc.options,
				pos = pos(sc.trig, key_path(ctx, sp, "trig")) }
		end)

	if t.subsystems ~= nil then
		local p = key_path(ctx, base, "subsystems")
		expect(ctx, nil, p, t.subsystems, "a table")
		local info = M.info(t)
		local mount_jpaths = info and info.mount_jpaths or {}
		local keys, ints = {}, {}
		for k in pairs(t.subsystems) do
			if type(k) == "number" and k == math.floor(k) then ints[#ints + 1] = k
			elseif type(k) == "string" then keys[#keys + 1] = k
			else fail(ctx, nil, p, "invalid value: a table must be a list (keys 1..n) or have only string keys") end
		end
		table.sort(keys)
		table.sort(ints)
		local function sub(k, anchor)
			local v = t.subsystems[k]
			local sp = mount_jpaths[k] or key_path(ctx, p, k)
			local sinfo = type(v) == "table" and M.info(v)
			if sinfo then
				if ctx.shallow then return nil end
				return M.normalize(v, { file = sinfo.file, json = sinfo.json, jbase = sinfo.jbase or "$",
					lbase = "", shallow = ctx.shallow })
			end
			if type(v) ~= "table" or v == json_write.null then
				fail(ctx, anchor, sp, "expected a system, got " .. typename(v))
			end
			return M.normalize(v, { file = ctx.file, json = ctx.json, jbase = sp, lbase = sp,
				shallow = ctx.shallow })
		end
		for _, k in ipairs(keys) do
			local sp = mount_jpaths[k] or key_path(ctx, p, k)
			if not k:match(M.NAME) then
				fail(ctx, k, sp, "invalid name '" .. k .. NAME_ERR)
			end
			S.named[#S.named + 1] = { name = k, sys = sub(k, k), pos = pos(k, sp) }
		end
		for _, k in ipairs(ints) do
			S.unnamed[#S.unnamed + 1] = sub(k, nil)
		end
	end
	return S
end

return M
