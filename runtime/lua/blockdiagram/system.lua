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

-- The predicates below are remembered (utils.memoize): validation asks
-- about the same few names and references again and again (a file mounted
-- many times is validated at load and at flatten time).
local remembered = require("utils").memoize

-- True when r is a valid block reference: names joined by "/" (each name
-- starts with a letter or "_"; no empty name).
M.valid_ref = remembered(function(r)
	return type(r) == "string" and r:find("^[A-Za-z_][A-Za-z0-9_/-]*$") ~= nil
		and not r:find("/[^A-Za-z_]") and r:sub(-1) ~= "/"
end)

-- True when s is a valid name (M.NAME).
M.valid_name = remembered(function(s)
	return s:match(M.NAME) ~= nil
end)

-- Splits a port reference "B.p" into B, p; an iblock end "B" gives B, nil.
-- Returns nil when invalid.
function M.split_end(r)
	if type(r) ~= "string" then return nil end
	local b, p = r:match("^([^.]*)%.(.*)$")
	if not b then b = r end
	if not M.valid_ref(b) then return nil end
	if p and not M.valid_name(p) then return nil end
	return b, p
end

-- True when r is a valid connection end (BLOCK.PORT or BLOCK).
M.valid_end = remembered(function(r)
	return M.split_end(r) ~= nil
end)

-- The fqn of `name` declared at mount path `path`.
function M.join(path, name)
	if path == "" then return name end
	return path .. "/" .. name
end

local typename = json_write.typename
local byte, huge = string.byte, math.huge

-- The deepest nesting of tables in a config value: JSON's limit
-- (blockdiagram.json_read), so a usc value has a JSON form.
local MAX_VALUE_DEPTH = require("blockdiagram.json_read").MAX_DEPTH

-- Context of one validation: ctx.file, ctx.json (bool), ctx.jbase.
-- Item paths are strings: Lua style "blocks[2].typ" (1-based) or JSON
-- "$.blocks[1].typ" (0-based). Validation runs twice per element (when a
-- file is loaded and when it is flattened) and almost never fails, so a
-- path is passed as its parts (a base string and up to three keys) and
-- joined only for an error message or the position of a JSON element.
local function key_path(ctx, path, k)
	if type(k) == "number" then
		return path .. "[" .. (ctx.json and k - 1 or k) .. "]"
	end
	if path == "" then return k end
	return path .. "." .. k
end

-- The item path of base followed by the keys k1, k2, k3 (nil: no key).
local function path_of(ctx, base, k1, k2, k3)
	local p = base
	if k1 ~= nil then p = key_path(ctx, p, k1) end
	if k2 ~= nil then p = key_path(ctx, p, k2) end
	if k3 ~= nil then p = key_path(ctx, p, k3) end
	return p
end

-- The parts of a path with key k appended.
local function append(ctx, base, k1, k2, k3, k)
	if k1 == nil then return base, k end
	if k2 == nil then return base, k1, k end
	if k3 == nil then return base, k1, k2, k end
	return path_of(ctx, base, k1, k2, k3), k
end

-- Raises the validation error `problem` at item `path` (rules section 2).
local function fail(ctx, anchor, path, problem)
	if ctx.json then diag.raise(diag.pos(ctx.file, nil, path), problem) end
	diag.raise(diag.pos(ctx.file, anchor, nil, ctx.section, ctx.nth), path .. ": " .. problem)
end

-- The position of an element at base.k1.k2.k3 (its item path only in JSON;
-- in Lua the section of the list being validated, ctx.section).
local function position(ctx, anchor, base, k1, k2, k3)
	if ctx.json then return diag.pos(ctx.file, anchor, path_of(ctx, base, k1, k2, k3)) end
	return diag.pos(ctx.file, anchor, nil, ctx.section, ctx.nth)
end



-- Whether v is a list (keys 1..n) or empty.
local function is_list(v)
	return type(v) == "table" and json_write.table_kind(v) ~= nil
		and (next(v) == nil or json_write.table_kind(v) == "array")
end

-- Raises "expected WHAT, got T" at base.k1.k2.k3 unless v is `what`.
local function expect(ctx, anchor, v, what, base, k1, k2, k3)
	local ok
	if what == "a string" then ok = type(v) == "string"
	elseif what == "a table" then ok = type(v) == "table" and v ~= json_write.null
	elseif what == "a list" then ok = v ~= json_write.null and is_list(v)
	elseif what == "a number" then ok = type(v) == "number" end
	if not ok then
		fail(ctx, anchor, path_of(ctx, base, k1, k2, k3), "expected " .. what .. ", got " .. typename(v))
	end
end

-- Raises "unknown key" for the first key (byte order) of t not in
-- `allowed`; t is at base.k1.k2.
local function check_keys(ctx, anchor, t, allowed, base, k1, k2)
	local bad
	for k in pairs(t) do
		if not allowed[k] then bad = bad or {}; bad[#bad + 1] = tostring(k) end
	end
	if bad then
		table.sort(bad)
		fail(ctx, anchor, key_path(ctx, path_of(ctx, base, k1, k2), bad[1]), "unknown key '" .. bad[1] .. "'")
	end
end

-- Checks that element v at base.k1.k2 is a table with only the allowed
-- keys and every key of the list `required`.
local function element(ctx, anchor, v, allowed, required, base, k1, k2)
	expect(ctx, anchor, v, "a table", base, k1, k2)
	check_keys(ctx, anchor, v, allowed, base, k1, k2)
	for _, k in ipairs(required) do
		if v[k] == nil then fail(ctx, anchor, path_of(ctx, base, k1, k2), "missing key '" .. k .. "'") end
	end
end

-- Whether the entries of table v (of table kind `kind`, nested `depth`
-- tables deep) pass check_value: the same rules, without sorting keys or
-- building paths. Values nearly always pass; only when one does not does
-- check_value walk in its own order (sorted keys) to name the first
-- problem, so the error is the same. A table that contains itself nests
-- too deep here and is left to check_value too.
local valid_entries
local function valid_value(v, depth)
	local t = typename(v)
	if t == "string" then
		return byte(v) ~= 35 or M.valid_ref(v:sub(2)) -- 35: "#"
	elseif t == "number" then
		return v == v and v ~= huge and v ~= -huge
	elseif t == "table" then
		local kind = json_write.table_kind(v)
		return kind ~= nil and depth < MAX_VALUE_DEPTH and valid_entries(v, kind, depth + 1)
	end
	return t == "boolean"
end

function valid_entries(v, kind, depth)
	if kind == "array" then
		for i = 1, #v do
			if not valid_value(v[i], depth) then return false end
		end
	else
		for _, x in pairs(v) do
			if not valid_value(x, depth) then return false end
		end
	end
	return true
end

-- Checks a config value at base.k1.k2.k3 (and everything inside it):
-- strings, booleans, finite numbers, list or string-keyed tables. Also
-- checks the syntax of "#ref" strings. Returns the table kind of a table.
local function check_value(ctx, anchor, v, base, k1, k2, k3)
	local t = typename(v)
	if t == "string" then
		if v:sub(1, 1) == "#" and not M.valid_ref(v:sub(2)) then
			fail(ctx, v, path_of(ctx, base, k1, k2, k3), "invalid block reference '" .. v .. "'")
		end
	elseif t == "number" then
		if v ~= v or v == math.huge or v == -math.huge then
			fail(ctx, anchor, path_of(ctx, base, k1, k2, k3), "invalid number (NaN or infinity)")
		end
	elseif t == "table" then
		local kind = json_write.table_kind(v)
		if not kind then
			fail(ctx, anchor, path_of(ctx, base, k1, k2, k3),
				"invalid value: a table must be a list (keys 1..n) or have only string keys")
		end
		-- the tables being checked, innermost last: a value that contains
		-- itself or nests deeper than JSON may is refused here, before any
		-- recursive walk (copy, encode) of it would overflow the stack
		local open = ctx.open_values
		if not open then open = { n = 0 }; ctx.open_values = open end
		if open.n < MAX_VALUE_DEPTH and valid_entries(v, kind, open.n + 1) then return kind end
		if open[v] then
			fail(ctx, anchor, path_of(ctx, base, k1, k2, k3), "invalid value: a table that contains itself")
		end
		if open.n >= MAX_VALUE_DEPTH then
			fail(ctx, anchor, path_of(ctx, base, k1, k2, k3), "nested deeper than " .. MAX_VALUE_DEPTH .. " levels")
		end
		open[v], open.n = true, open.n + 1
		if kind == "array" then
			for i = 1, #v do check_value(ctx, anchor, v[i], append(ctx, base, k1, k2, k3, i)) end
		else
			local only = M.single_key(v)
			if only ~= nil then
				check_value(ctx, anchor, v[only], append(ctx, base, k1, k2, k3, only))
			else
				for _, k in ipairs(sorted_keys(v)) do check_value(ctx, anchor, v[k], append(ctx, base, k1, k2, k3, k)) end
			end
		end
		open[v], open.n = nil, open.n - 1
		return kind
	elseif t ~= "boolean" then
		fail(ctx, anchor, path_of(ctx, base, k1, k2, k3), "invalid value of type " .. t)
	end
end

-- Checks a config/options table at base.k1.k2: valid values, string keys only.
local function check_config_table(ctx, anchor, v, base, k1, k2)
	expect(ctx, anchor, v, "a table", base, k1, k2)
	if check_value(ctx, anchor, v, base, k1, k2) ~= "object" then
		fail(ctx, anchor, path_of(ctx, base, k1, k2), "expected a table with string keys, got a list")
	end
end

-- Checks a list of strings at base.k1.k2, calling check(ctx, s, anchor,
-- base, k1, k2, i) on each when given.
local function list_of_strings(ctx, anchor, v, check, base, k1, k2)
	expect(ctx, anchor, v, "a list", base, k1, k2)
	for i = 1, #v do
		local s = v[i]
		if type(s) ~= "string" then
			expect(ctx, anchor, s, "a string", append(ctx, base, k1, k2, nil, i))
		end
		if check then check(ctx, s, anchor, append(ctx, base, k1, k2, nil, i)) end
	end
end

-- Raises unless r (at base.k1.k2.k3) is a valid block reference.
local function ref_check(ctx, r, anchor, base, k1, k2, k3)
	if not M.valid_ref(r) then
		fail(ctx, anchor, path_of(ctx, base, k1, k2, k3), "invalid block reference '" .. r .. "'")
	end
end

-- ref_check with the reference as its own anchor (a list of references).
local function self_ref_check(ctx, r, _, base, k1, k2, k3)
	ref_check(ctx, r, r, base, k1, k2, k3)
end

-- Raises unless r (at base.k1.k2.k3) is a connection end (string).
local function end_check(ctx, r, anchor, base, k1, k2, k3)
	expect(ctx, anchor, r, "a string", base, k1, k2, k3)
	if not M.valid_end(r) then
		fail(ctx, anchor, path_of(ctx, base, k1, k2, k3),
			"invalid port reference '" .. r .. "' (expected BLOCK.PORT or BLOCK)")
	end
end

local NAME_ERR = "' (expected [A-Za-z_][A-Za-z0-9_-]*)"

-- The anchors of list elements (their first line with it is their line).
local function by_name(e) return type(e.name) == "string" and e.name or nil end
local function by_trig(e) return type(e.trig) == "string" and e.trig or nil end
local function by_ends(e)
	return type(e.src) == "string" and e.src or type(e.tgt) == "string" and e.tgt or nil
end

-- Calls fn(ctx, S, element, anchor, p, i) for each element of the list at
-- key `key` of table `tbl` (tbl at base.k1), once it is checked to be a
-- table with only `allowed` keys and the `required` ones; p is the list's
-- path (S is nil when only validating).
local function each_element(ctx, S, tbl, key, anchor_of, allowed, required, fn, base, section)
	local list = tbl[key]
	if list == nil then return end
	local p = path_of(ctx, base, key)
	expect(ctx, nil, list, "a list", p)
	ctx.section = section
	-- how many earlier elements of the list have each anchor (the line rule's nth)
	local earlier = ctx.section and {}
	for i, e in ipairs(list) do
		local anchor = type(e) == "table" and anchor_of(e) or nil
		if earlier and type(anchor) == "string" then
			ctx.nth = earlier[anchor] or 0
			earlier[anchor] = ctx.nth + 1
		end
		element(ctx, anchor, e, allowed, required, p, i)
		fn(ctx, S, e, anchor, p, i)
		ctx.nth = nil
	end
	ctx.section = nil
end

-- The ends of a connection (declared or to remove) at p[i]; returns its position.
local function check_ends(ctx, c, anchor, p, i)
	if c.src == nil and c.tgt == nil then
		fail(ctx, anchor, key_path(ctx, p, i), "a connection needs 'src' or 'tgt'")
	end
	if c.src ~= nil then end_check(ctx, c.src, anchor, p, i, "src") end
	if c.tgt ~= nil then end_check(ctx, c.tgt, anchor, p, i, "tgt") end
	return position(ctx, anchor, p, i, c.src ~= nil and "src" or "tgt")
end

local BLOCK_KEYS = { name = true, type = true }
local BLOCK_REQUIRED = { "name", "type" }

local function block_element(ctx, S, b, anchor, p, i)
	expect(ctx, anchor, b.name, "a string", p, i, "name")
	expect(ctx, anchor, b.type, "a string", p, i, "type")
	if not M.valid_name(b.name) then
		fail(ctx, anchor, path_of(ctx, p, i, "name"), "invalid name '" .. b.name .. NAME_ERR)
	end
	if ctx.seen_blocks[b.name] then fail(ctx, anchor, key_path(ctx, p, i), "duplicate block '" .. b.name .. "'") end
	ctx.seen_blocks[b.name] = true
	if S then S.pos_of[b] = position(ctx, b.name, p, i, "name") end
end

local CONFIG_KEYS = { name = true, config = true }
local CONFIG_REQUIRED = { "name", "config" }

-- The only key of t, or nil when t has none or several.
function M.single_key(t)
	local k = next(t)
	if k ~= nil and next(t, k) == nil then return k end
	return nil
end

local function config_element(ctx, S, c, anchor, p, i)
	expect(ctx, anchor, c.name, "a string", p, i, "name")
	ref_check(ctx, c.name, anchor, p, i, "name")
	check_config_table(ctx, anchor, c.config, p, i, "config")
	if not S then return end
	local pos = position(ctx, c.name, p, i, "name")
	-- The keys set for a block so far in this system: the first
	-- configuration's table itself, a set of keys once there is a second.
	local first = ctx.first_config[c.name]
	if first == nil then
		-- no key of it is a duplicate: its values are the table itself
		-- (flattening only reads them)
		ctx.first_config[c.name] = c.config
		S.configs[#S.configs + 1] = { ref = c.name, values = c.config, pos = pos }
		return
	end
	local entry = { ref = c.name, values = {}, pos = pos }
	S.configs[#S.configs + 1] = entry
	ctx.seen_keys = ctx.seen_keys or {}
	local seen = ctx.seen_keys[c.name]
	if not seen then
		seen = {}
		for k in pairs(first) do seen[k] = true end
		ctx.seen_keys[c.name] = seen
	end
	for _, k in ipairs(sorted_keys(c.config)) do
		if seen[k] then
			if S.dups == M.EMPTY then S.dups = {} end
			S.dups[#S.dups + 1] = { ref = c.name, key = k, pos = entry.pos }
		else
			seen[k] = true
			entry.values[k] = c.config[k]
		end
	end
end

local CONNECTION_KEYS = { src = true, tgt = true, type = true, config = true }
local NONE = {}

local function connection_element(ctx, S, c, anchor, p, i)
	local at = check_ends(ctx, c, anchor, p, i)
	if c.type ~= nil then expect(ctx, anchor, c.type, "a string", p, i, "type") end
	if (c.src == nil or c.tgt == nil) and c.type == nil then
		fail(ctx, anchor, key_path(ctx, p, i), "a connection with one end needs a 'type'")
	end
	if c.config ~= nil then check_config_table(ctx, anchor, c.config, p, i, "config") end
	if S then S.pos_of[c] = at end
end

local REMOVE_KEYS = { blocks = true, connections = true, configurations = true }
local REMOVE_CONNECTION_KEYS = { src = true, tgt = true }

local function remove_connection_element(ctx, S, c, anchor, p, i)
	local at = check_ends(ctx, c, anchor, p, i)
	if S then S.removes.connections[i] = { src = c.src, tgt = c.tgt, pos = at } end
end

local REMOVE_CONFIG_KEYS = { name = true, keys = true }
local NAME_REQUIRED = { "name" }

local function remove_config_element(ctx, S, c, anchor, p, i)
	expect(ctx, anchor, c.name, "a string", p, i, "name")
	ref_check(ctx, c.name, anchor, p, i, "name")
	if c.keys ~= nil then list_of_strings(ctx, anchor, c.keys, nil, p, i, "keys") end
	if S then
		S.removes.configurations[i] = { ref = c.name, keys = c.keys, pos = position(ctx, c.name, p, i, "name") }
	end
end

local SCHEDULE_KEYS = { trig = true, plugin = true, blocks = true, options = true }
local SCHEDULE_REQUIRED = { "trig", "plugin" }

local function schedule_element(ctx, S, sc, anchor, p, i)
	expect(ctx, anchor, sc.trig, "a string", p, i, "trig")
	ref_check(ctx, sc.trig, anchor, p, i, "trig")
	expect(ctx, anchor, sc.plugin, "a string", p, i, "plugin")
	if sc.blocks ~= nil then list_of_strings(ctx, anchor, sc.blocks, ref_check, p, i, "blocks") end
	if sc.options ~= nil then check_config_table(ctx, anchor, sc.options, p, i, "options") end
	if S then
		S.schedules[i] = { trig = sc.trig, plugin = sc.plugin, blocks = sc.blocks, options = sc.options,
			pos = position(ctx, sc.trig, p, i, "trig") }
	end
end

-- The normalized form of subsystem k of t (nil when only validating a
-- marked one: it was validated when it was made).
local function subsystem(ctx, t, p, mount_jpaths, k, anchor)
	local v = t.subsystems[k]
	local sinfo = type(v) == "table" and M.info(v)
	if sinfo then
		if ctx.shallow then return nil end
		return M.normalize(v, { file = sinfo.file, json = sinfo.json, jbase = sinfo.jbase or "$",
			lbase = "", shallow = ctx.shallow })
	end
	local sp = mount_jpaths[k] or key_path(ctx, p, k)
	if type(v) ~= "table" or v == json_write.null then
		fail(ctx, anchor, sp, "expected a system, got " .. typename(v))
	end
	return M.normalize(v, { file = ctx.file, json = ctx.json, jbase = sp, lbase = sp,
		shallow = ctx.shallow })
end

-- The list no normalized system adds to: what an absent key becomes (most
-- systems remove nothing, schedule nothing and declare no node
-- configurations). Writing to it is an internal error.
M.EMPTY = setmetatable({}, { __newindex = function()
	error("internal error: the shared empty list was written to", 2)
end })
local NO_REMOVES = { blocks = M.EMPTY, connections = M.EMPTY, configurations = M.EMPTY }

-- A new list for the elements of source key value v, M.EMPTY when absent.
local function list_for(v)
	if v == nil then return M.EMPTY end
	return {}
end

-- Normalizes the system table t declared in ctx.file (validating it).
-- ctx: { file, json, jbase ("$" or "$.subsystems.x"), lbase ("" or
-- "subsystems.x"), shallow (only validate, and don't descend into marked
-- subsystems) }. Returns the record used by flattening (nil when
-- shallow); raises an error diagnostic.
function M.normalize(t, ctx)
	local base = ctx.json and ctx.jbase or ctx.lbase

	if type(t) ~= "table" or t == json_write.null then
		fail(ctx, nil, base == "" and "system" or base, "expected a system, got " .. typename(t))
	end
	check_keys(ctx, nil, t, SYSTEM_KEYS, base)
	local S
	if not ctx.shallow then
		local r = t.remove
		local removes = NO_REMOVES
		if type(r) == "table" then
			removes = { blocks = list_for(r.blocks), connections = list_for(r.connections),
				configurations = list_for(r.configurations) }
		end
		-- blocks and connections are the declared elements themselves (they
		-- have the fields flattening reads), their positions in pos_of (per
		-- system: one element table may be declared in two files)
		S = { file = ctx.file, imports = list_for(t.imports), blocks = t.blocks or M.EMPTY,
			node_configs = list_for(t.node_configurations), configs = list_for(t.configurations),
			connections = t.connections or M.EMPTY, named = list_for(t.subsystems), unnamed = M.EMPTY,
			removes = removes, schedules = list_for(t.schedules), dups = M.EMPTY,
			pos_of = (t.blocks or t.connections) and {} or M.EMPTY }
	end
	-- what was declared so far (configurations: only when normalizing, key
	-- sets only for a block configured twice)
	ctx.seen_blocks, ctx.first_config, ctx.seen_keys = {}, S and {} or nil, nil

	if t.imports ~= nil then
		list_of_strings(ctx, nil, t.imports, nil, base, "imports")
		if S then
			local earlier = {}
			for i, v in ipairs(t.imports) do
				ctx.section, ctx.nth = "imports", earlier[v] or 0
				earlier[v] = ctx.nth + 1
				S.imports[i] = { name = v, pos = position(ctx, v, base, "imports", i) }
				ctx.section, ctx.nth = nil, nil
			end
		end
	end

	each_element(ctx, S, t, "blocks", by_name, BLOCK_KEYS, BLOCK_REQUIRED, block_element, base, "blocks")

	if t.node_configurations ~= nil then
		local p = key_path(ctx, base, "node_configurations")
		expect(ctx, nil, t.node_configurations, "a table", p)
		if json_write.table_kind(t.node_configurations) ~= "object" then
			fail(ctx, nil, p, "expected a table with string keys, got a list")
		end
		for _, name in ipairs(sorted_keys(t.node_configurations)) do
			local nc = t.node_configurations[name]
			if not M.valid_name(name) then
				fail(ctx, name, key_path(ctx, p, name), "invalid name '" .. name .. NAME_ERR)
			end
			element(ctx, name, nc, { type = true, config = true }, { "type", "config" }, p, name)
			expect(ctx, name, nc.type, "a string", p, name, "type")
			check_value(ctx, name, nc.config, p, name, "config")
			if S then
				S.node_configs[#S.node_configs + 1] = { name = name, type = nc.type, config = nc.config,
					pos = position(ctx, name, p, name) }
			end
		end
	end

	each_element(ctx, S, t, "configurations", by_name, CONFIG_KEYS, CONFIG_REQUIRED, config_element, base, "configurations")
	each_element(ctx, S, t, "connections", by_ends, CONNECTION_KEYS, NONE, connection_element, base)

	if t.remove ~= nil then
		local p = key_path(ctx, base, "remove")
		expect(ctx, nil, t.remove, "a table", p)
		check_keys(ctx, nil, t.remove, REMOVE_KEYS, p)
		local r = t.remove
		if r.blocks ~= nil then
			list_of_strings(ctx, nil, r.blocks, self_ref_check, p, "blocks")
			if S then
				local earlier = {}
				for i, v in ipairs(r.blocks) do
					ctx.section, ctx.nth = "remove", earlier[v] or 0
					earlier[v] = ctx.nth + 1
					S.removes.blocks[i] = { ref = v, pos = position(ctx, v, p, "blocks", i) }
					ctx.section, ctx.nth = nil, nil
				end
			end
		end
		each_element(ctx, S, r, "connections", by_ends, REMOVE_CONNECTION_KEYS, NONE,
			remove_connection_element, p, "remove")
		each_element(ctx, S, r, "configurations", by_name, REMOVE_CONFIG_KEYS, NAME_REQUIRED,
			remove_config_element, p, "remove")
	end

	each_element(ctx, S, t, "schedules", by_trig, SCHEDULE_KEYS, SCHEDULE_REQUIRED, schedule_element, base, "schedules")

	if t.subsystems ~= nil then
		local p = key_path(ctx, base, "subsystems")
		expect(ctx, nil, t.subsystems, "a table", p)
		local info = M.info(t)
		local mount_jpaths = info and info.mount_jpaths or NONE
		local keys, ints = {}, {}
		for k in pairs(t.subsystems) do
			if type(k) == "number" and k == math.floor(k) then ints[#ints + 1] = k
			elseif type(k) == "string" then keys[#keys + 1] = k
			else fail(ctx, nil, p, "invalid value: a table must be a list (keys 1..n) or have only string keys") end
		end
		table.sort(keys)
		table.sort(ints)
		for _, k in ipairs(keys) do
			if not M.valid_name(k) then
				fail(ctx, k, mount_jpaths[k] or key_path(ctx, p, k), "invalid name '" .. k .. NAME_ERR)
			end
			local sys = subsystem(ctx, t, p, mount_jpaths, k, k)
			if S then
				local at = ctx.json and (mount_jpaths[k] or key_path(ctx, p, k)) or nil
				S.named[#S.named + 1] = { name = k, sys = sys, pos = diag.pos(ctx.file, k, at) }
			end
		end
		for _, k in ipairs(ints) do
			local sys = subsystem(ctx, t, p, mount_jpaths, k, nil)
			if S then
				if S.unnamed == M.EMPTY then S.unnamed = {} end
				S.unnamed[#S.unnamed + 1] = sys
			end
		end
	end
	return S
end

return M
