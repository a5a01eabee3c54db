-- Checks of a flat model against the block catalog (docs/catalog.md):
-- block types, imports, config names, value types and lengths (struct
-- fields too), port names, directions, types and lengths on both ends of
-- every connection with the catalog's dynamics, composability, trigger
-- chains (rules section 9).
local chains = require("blockdiagram.chains")
local constraints = require("blockdiagram.constraints")
local diag = require("blockdiagram.diag")
local json_read = require("blockdiagram.json_read")
local json_write = require("blockdiagram.json_write")
local sorted_keys = require("utils").sorted_keys

local M = {}

local indexes = setmetatable({}, { __mode = "k" })

-- The catalog indexed by block type and type name (cached per catalog).
function M.index(catalog)
	local idx = indexes[catalog]
	if idx then return idx end
	idx = { blocks = {}, types = {} }
	for _, b in ipairs(catalog.blocks or {}) do
		local r = { type = b.type, module = b.module, kind = b.kind, ports = {}, configs = {},
			counted = {}, proto = b }
		for _, a in ipairs(b.attrs or {}) do
			if a == "trigger" then r.trigger = true end
			if a == "active" then r.active = true end
		end
		for _, p in ipairs(b.ports or {}) do r.ports[p.name] = p end
		for _, c in ipairs(b.configs or {}) do
			if c.count_config then r.counted[#r.counted + 1] = c else r.configs[c.name] = c end
		end
		idx.blocks[b.type] = r
	end
	for _, t in ipairs(catalog.types or {}) do
		local r = { name = t.name, kind = t.kind, size = t.size, fields = {} }
		for _, f in ipairs(t.fields or {}) do r.fields[f.name] = f end
		idx.types[t.name] = r
	end
	indexes[catalog] = idx
	return idx
end

-- Reads a catalog JSON file. Returns the catalog or nil and a message.
function M.read_catalog(path)
	local c, err = json_read.read_file(path)
	if not c then return nil, err end
	if type(c) ~= "table" or type(c.blocks) ~= "table" then
		return nil, path .. ": not a block catalog (no 'blocks')"
	end
	return c
end

-- Kind and attributes of a block type for schedules (nil: unknown type).
function M.classify(catalog, typ)
	local b = M.index(catalog).blocks[typ]
	if not b then return nil end
	return { kind = b.kind, trigger = b.trigger, active = b.active }
end

local typename = json_write.typename

-- How values of the basic type `name` are checked.
local function num_class(name)
	if name == "float" or name == "double" then return "float" end
	if name == "bool" or name == "_Bool" then return "bool" end
	if name == "char" then return "char" end
	if name:find("unsigned", 1, true) or name:match("^uint") or name == "size_t" then return "unsigned" end
	return "signed"
end

-- Whether v is a non-empty list.
local function is_list(v)
	return type(v) == "table" and json_write.table_kind(v) == "array"
end

local check_value, check_file

-- Checks one element (not an array) of type `tname`; returns a problem or nil.
local function check_elem(idx, v, tname, path, flen)
	local at = path ~= "" and ("at " .. path .. ": ") or ""
	if tname:sub(-1) == "*" then
		if type(v) ~= "string" or v:sub(1, 1) ~= "#" then
			local got = type(v) == "string" and ("'" .. v .. "'") or typename(v)
			return at .. "expected a block reference \"#name\", got " .. got
		end
		return nil
	end
	local t = idx.types[tname]
	if not t then return nil end -- a type the catalog does not describe
	if t.kind == "struct" then
		if type(v) ~= "table" or json_write.table_kind(v) ~= "object" then
			return at .. "expected a table of the fields of " .. tname .. ", got " .. typename(v)
		end
		local has_ptr = false
		for _, f in pairs(t.fields) do
			if f.type:sub(-1) == "*" then has_ptr = true end
		end
		for _, k in ipairs(sorted_keys(v)) do
			local f = t.fields[k]
			local fp = path == "" and k or (path .. "." .. k)
			if not f then
				if not (k == "measure" and has_ptr) then
					return "at " .. fp .. ": " .. tname .. " has no field '" .. k .. "'"
				end
			else
				local p = check_value(idx, v[k], f.type, 0, f.len or 1, fp, true)
				if p then return p end
			end
		end
		return nil
	end
	local class = num_class(tname)
	if class == "char" then
		if type(v) ~= "string" then return at .. "expected a string, got " .. typename(v) end
		if flen and flen > 0 and #v + 1 > flen then
			return at .. "string longer than " .. (flen - 1) .. " characters"
		end
		return nil
	end
	if class == "bool" then
		if type(v) ~= "boolean" and v ~= 0 and v ~= 1 then
			return at .. "expected a boolean, got " .. typename(v)
		end
		return nil
	end
	if type(v) ~= "number" then return at .. "expected a number (" .. tname .. "), got " .. typename(v) end
	if class == "float" then return nil end
	if v ~= math.floor(v) then return at .. "integer expected, got " .. json_write.number(v) end
	local bits = 8 * (t.size or 4)
	local lo, hi
	if class == "unsigned" then lo, hi = 0, 2 ^ bits - 1 else lo, hi = -2 ^ (bits - 1), 2 ^ (bits - 1) - 1 end
	if v < lo or v > hi then
		return at .. "value " .. json_write.number(v) .. " out of range for " .. tname
	end
	return nil
end

-- Checks a value of `len` elements of type tname against min/max (max 0:
-- unbounded). field: a struct field (char arrays are strings there).
function check_value(idx, v, tname, min, max, path, field)
	local t = idx.types[tname]
	if tname == "char" or (t and t.kind == "basic" and num_class(tname) == "char") then
		if field then return check_elem(idx, v, tname, path, max) end
		if type(v) ~= "string" then
			return (path ~= "" and ("at " .. path .. ": ") or "") .. "expected a string, got " .. typename(v)
		end
		if max and max > 0 and #v + 1 > max then
			return "at most " .. max .. " values, got " .. (#v + 1)
		end
		return nil
	end
	local n, elems
	if is_list(v) then n, elems = #v, v
	elseif type(v) == "table" and next(v) == nil then n, elems = 0, {}
	else n, elems = 1, { v } end
	if max and max > 0 and n > max then
		return (path ~= "" and ("at " .. path .. ": ") or "") .. "at most " .. max .. " values, got " .. n
	end
	if n > 0 and min and n < min then
		return (path ~= "" and ("at " .. path .. ": ") or "") .. "at least " .. min .. " values, got " .. n
	end
	for i, e in ipairs(elems) do
		local p = check_elem(idx, e, tname, (elems == v) and (path .. "[" .. i .. "]") or path)
		if p then return p end
	end
	return nil
end

-- The integer a length or count config's value gives: a number, or a
-- list of one number (what the runtime sets from either); else nil.
local function int_value(v)
	if type(v) == "number" then return v end
	if type(v) == "table" and #v == 1 and type(v[1]) == "number" and next(v, next(v)) == nil then return v[1] end
	return nil
end

-- The prototype config that key k of a block with configuration cfg names
-- (counted configs as STEM0..STEM(n-1)), or nil.
local function find_config(proto, k, cfg)
	local c = proto.configs[k]
	if c then return c end
	for _, cc in ipairs(proto.counted) do
		local i = k:match("^" .. cc.name:gsub("%p", "%%%0") .. "(%d+)$")
		if i then
			local n = int_value(cfg[cc.count_config]) or 1
			if tonumber(i) < n and not (i:match("^0%d")) then return cc end
		end
	end
	return nil
end

-- A type_config value counts as set when it is a non-empty string.
local function type_set(v)
	return type(v) == "string" and v ~= ""
end

-- Effective type and max length of config c in configuration cfg.
local function config_shape(c, cfg)
	local tname = c.type
	if c.type_config and type_set(cfg[c.type_config]) then tname = cfg[c.type_config] end
	local max = c.max
	if c.len_config and int_value(cfg[c.len_config]) then max = int_value(cfg[c.len_config]) end
	return tname, c.min, max
end

-- Effective (type, len) of port p of a block with configuration cfg, for
-- direction dir ("in" or "out").
local function port_shape(p, dir, cfg)
	local d = p[dir]
	local tname, len = d.type, d.len or 1
	if p.type_config and type_set(cfg[p.type_config]) then tname = cfg[p.type_config] end
	if p.len_config and int_value(cfg[p.len_config]) then len = int_value(cfg[p.len_config]) end
	return tname, len
end

-- Whether port p exists on a block with configuration cfg (docs/catalog.md).
local function port_exists(p, cfg)
	if p.dynamic then
		if p.type_config then
			if not type_set(cfg[p.type_config]) then return false end
		elseif p.len_config and cfg[p.len_config] == nil then
			return false
		end
	end
	for _, dir in ipairs({ "in", "out" }) do
		local d = p[dir]
		if d and d.type == json_write.null and not (p.type_config and type_set(cfg[p.type_config])) then
			return false
		end
	end
	return true
end

-- The configuration cfg of a block or iblock (prototype proto) as its
-- shapes read it: a plain config's "&N" value replaced by node
-- configuration N's config when N exists with the config's type (what the
-- launcher sets). Returns it (cfg itself when it holds no "&N" value: no
-- copy) and the set of keys whose "&N" does not resolve (nil when none):
-- those are dropped from it, and what they shape is not checked (their
-- error is given at the key itself, or by flatten for an unknown N).
-- Values are still checked from cfg.
local function shaping_config(cx, proto, cfg)
	local view, unresolved
	for k, v in pairs(cfg) do
		if type(v) == "string" and v:sub(1, 1) == "&" then
			local c = proto.configs[k]
			if c and type(c.type) == "string" and not c.type_config then
				if not view then
					view = {}
					for kk, vv in pairs(cfg) do view[kk] = vv end
				end
				local ncs = cx.flat.node_configurations
				local nc = ncs and ncs[v:sub(2)]
				if nc and nc.type == c.type then
					view[k] = nc.config
				else
					view[k] = nil
					unresolved = unresolved or {}
					unresolved[k] = true
				end
			end
		end
	end
	return view or cfg, unresolved
end

-- An end of a flat connection, nil when absent (JSON null).
local function end_of(e)
	if e == json_write.null then return nil end
	return e
end

-- The recorded position of a flat model element (blockdiagram.flatten
-- requires this module, so it is looked up when first needed).
local positions
local function positions_of(e)
	positions = positions or require("blockdiagram.flatten").positions
	return positions[e]
end

-- The check of one flat model: cx = { flat, idx, diags, imports (set),
-- cfgs (block -> config), shapes and unresolved (block -> config as
-- shapes read it and its unresolved keys, shaping_config), cfg_pos (block -> key -> position), blocks
-- (name -> flat block), connected (set of "BLOCK.PORT.DIR", only kept
-- when an unconn_* check needs it) }. Everything is a plain function of
-- cx (no closures per model), and the text naming an element ("block 'x'
-- (type): ") is only built for a diagnostic.
local function add(cx, level, pos, msg, subject, code)
	cx.diags[#cx.diags + 1] = diag.make(level, pos, msg, subject, code)
end

-- The subject of a diagnostic about config k of element el: a block's
-- (el.name) or a connection's (its ends).
local function config_subject(el, k)
	if el.name then return { block = el.name, key = k } end
	local s = diag.connection(end_of(el.src), end_of(el.tgt))
	s.key = k
	return s
end

-- "block 'NAME' (TYPE): ", the start of a block's diagnostics.
local function block_where(b)
	return "block '" .. b.name .. "' (" .. b.type .. "): "
end

-- "connection 'SRC' -> 'TGT': ", the start of a connection's diagnostics.
local function conn_where(c)
	return "connection '" .. (end_of(c.src) or "nil") .. "' -> '" .. (end_of(c.tgt) or "nil") .. "': "
end

-- Whether the file at path can be read (a directory cannot).
local function readable(path)
	local f = io.open(path, "rb")
	if not f then return false end
	local _, err = f:read(1)
	f:close()
	return err == nil
end

-- Checks that the input file a file config k of block b names (its value
-- v, resolved by flatten: rules section 4.9) can be read.
function check_file(cx, b, pos, k, v)
	if type(v) ~= "string" or v == "" or v:sub(1, 1) == "&" then return end
	if not cx.readable(v) then
		add(cx, "error", pos, block_where(b) .. "config '" .. k .. "': cannot read file '" .. v .. "'",
			{ block = b.name, key = k }, "config-file")
	end
end

-- Checks value v of config k (prototype c) of an element (where(el) names
-- it) with configuration cfg; returns true when it has no problem.
local function check_config_value(cx, where, el, pos, cfg, c, k, v)
	local tname, min, max = config_shape(c, cfg)
	if type(tname) ~= "string" then return end -- its type_config has a bad value, reported there
	if type(v) == "string" and v:sub(1, 1) == "&" then
		local ncs = cx.flat.node_configurations
		local nc = ncs and ncs[v:sub(2)]
		if not nc then return end -- flatten reports it
		if nc.type ~= tname then
			add(cx, "error", pos, where(el) .. "config '" .. k .. "': node configuration '" .. v .. "' is of type '"
				.. nc.type .. "', expected '" .. tname .. "'", config_subject(el, k), "config-value")
			return
		end
		v = nc.config
	end
	if c.type_config and not cx.idx.types[tname] then
		add(cx, "error", pos, where(el) .. "config '" .. k .. "': unknown type '" .. tname .. "' (from '" .. c.type_config .. "')",
			config_subject(el, k), "config-value")
		return
	end
	local p = check_value(cx.idx, v, tname, min, max, "")
	if not p then p = constraints.problem(c, v, tname, cx.idx.blocks[el.type].configs, cfg, cx.unresolved[el.name or false]) end
	if p then add(cx, "error", pos, where(el) .. "config '" .. k .. "': " .. p, config_subject(el, k), "config-value") end
	return p == nil
end

-- The required configs of a block type (min >= 1, a fixed type), sorted;
-- cached in its index entry.
local function required_configs(proto)
	local req = proto.required
	if req then return req end
	req = {}
	for name, c in pairs(proto.configs) do
		if (c.min or 0) >= 1 and not c.type_config then req[#req + 1] = name end
	end
	table.sort(req)
	proto.required = req
	return req
end

-- The configs of a block type whose unset value is checked as its
-- declared default, sorted; cached in its index entry.
local function default_checked(proto)
	local list = proto.default_checked
	if list then return list end
	list = {}
	for name, c in pairs(proto.configs) do
		if constraints.checks_default(c) then list[#list + 1] = name end
	end
	table.sort(list)
	proto.default_checked = list
	return list
end

local NO_CONFIG = {}

-- Checks config key k of block b (prototype proto) with configuration cfg.
-- (shp, unres: cfg as shapes read it and its unresolved keys, shaping_config).
local function check_block_config(cx, b, proto, pos, cfg, shp, unres, k)
	local kpos = cx.cfg_pos[b.name][k] or pos
	local c = find_config(proto, k, shp)
	if not c then
		add(cx, "error", kpos, block_where(b) .. "unknown config '" .. k .. "'", { block = b.name, key = k }, "unknown-config")
	elseif c.type_config and unres and unres[c.type_config] then
		return -- its type is a node configuration that does not resolve, reported there
	elseif c.type_config and not type_set(shp[c.type_config]) then
		add(cx, "error", kpos, block_where(b) .. "config '" .. k .. "' needs '" .. c.type_config .. "' to be set",
			{ block = b.name, key = k }, "config-value")
	elseif check_config_value(cx, block_where, b, kpos, shp, c, k, cfg[k]) and c.file then
		check_file(cx, b, kpos, k, cfg[k])
	end
end

-- Checks block b: its type, module import, configs, required configs.
local function check_block(cx, b)
	local pos = positions_of(b)
	local proto = cx.idx.blocks[b.type]
	local cfg = cx.cfgs[b.name] or NO_CONFIG
	if not proto then
		add(cx, "error", pos, "block '" .. b.name .. "': unknown block type '" .. b.type .. "'", { block = b.name },
			"unknown-block-type")
		return
	end
	if proto.module and not cx.imports[proto.module] then
		add(cx, "error", pos, block_where(b) .. "module '" .. proto.module .. "' is not imported", { block = b.name },
			"module-not-imported")
	end
	local shp, unres = cx.shapes[b.name] or NO_CONFIG, cx.unresolved[b.name]
	local only = next(cfg)
	if only ~= nil and next(cfg, only) == nil then
		check_block_config(cx, b, proto, pos, cfg, shp, unres, only)
	else
		for _, k in ipairs(sorted_keys(cfg)) do check_block_config(cx, b, proto, pos, cfg, shp, unres, k) end
	end
	for _, name in ipairs(required_configs(proto)) do
		if cfg[name] == nil then
			add(cx, "error", pos, block_where(b) .. "required config '" .. name .. "' is not set",
				{ block = b.name, key = name }, "required-config")
		end
	end
	for _, name in ipairs(default_checked(proto)) do
		local c = proto.configs[name]
		if cfg[name] == nil then
			local p = constraints.problem(c, nil, c.type, proto.configs, shp, unres)
			if p then
				add(cx, "error", pos, block_where(b) .. "config '" .. name .. "': " .. p, { block = b.name, key = name },
					"config-value")
			end
		end
	end
end

-- Checks the end ref (direction dir, "an output"/"an input": what) of
-- connection c; returns false after an error, else true and the port's
-- type and length (nil when ref is absent or not a port of a known block).
local function check_conn_end(cx, c, pos, ref, dir, what)
	if not ref then return true end
	local dot = ref:find(".", 1, true)
	local bname = dot and ref:sub(1, dot - 1) or ref
	local pname = dot and ref:sub(dot + 1) or nil
	local b = cx.blocks[bname]
	local proto = b and cx.idx.blocks[b.type]
	if not proto then return true end
	local cfg = cx.shapes[bname] or NO_CONFIG
	if pname then
		local p = proto.ports[pname]
		local unres = cx.unresolved[bname]
		if p and unres and (unres[p.type_config or false] or unres[p.len_config or false]) then
			-- shaped by a node configuration that does not resolve, reported at that key
			if cx.connected then cx.connected[bname .. "." .. pname .. "." .. dir] = true end
			return true
		end
		if not p or not port_exists(p, cfg) then
			add(cx, "error", pos, conn_where(c) .. "block '" .. bname .. "' (" .. b.type .. ") has no port '" .. pname .. "'",
				diag.connection(end_of(c.src), end_of(c.tgt)), "unknown-port")
			return false
		elseif not p[dir] then
			add(cx, "error", pos, conn_where(c) .. "port '" .. ref .. "' is not " .. what,
				diag.connection(end_of(c.src), end_of(c.tgt)), "port-direction")
			return false
		end
		if cx.connected then cx.connected[bname .. "." .. pname .. "." .. dir] = true end
		return true, port_shape(p, dir, cfg)
	elseif proto.kind ~= "iblock" then
		add(cx, "error", pos, conn_where(c) .. "block '" .. bname .. "' (" .. b.type .. ") is not an iblock",
			diag.connection(end_of(c.src), end_of(c.tgt)), "not-an-iblock")
		return false
	end
	return true
end

-- Checks connection c: both ends, their types and lengths, its iblock type
-- and config.
local function check_connection(cx, c)
	local pos = positions_of(c)
	local src, tgt = end_of(c.src), end_of(c.tgt)
	local ok, stype, slen = check_conn_end(cx, c, pos, src, "out", "an output")
	if not ok then return end
	local tok, ttype, tlen = check_conn_end(cx, c, pos, tgt, "in", "an input")
	if not tok then return end
	if slen ~= nil and tlen ~= nil then
		if tostring(stype) ~= tostring(ttype) or slen ~= tlen then
			stype, ttype = tostring(stype), tostring(ttype)
		end
		if stype ~= ttype or slen ~= tlen then
			add(cx, "error", pos, conn_where(c) .. "'" .. src .. "' is " .. stype .. "[" .. slen
				.. "] but '" .. tgt .. "' is " .. ttype .. "[" .. tlen .. "]", diag.connection(src, tgt), "port-mismatch")
			return
		end
	end
	if c.type then
		local ib = cx.idx.blocks[c.type]
		if not ib or ib.kind ~= "iblock" then
			add(cx, "error", pos, conn_where(c) .. "unknown iblock type '" .. c.type .. "'", diag.connection(src, tgt),
				"unknown-iblock-type")
		else
			local cfg = c.config or NO_CONFIG
			local shp = shaping_config(cx, ib, cfg)
			for _, k in ipairs(sorted_keys(cfg)) do
				local cc = find_config(ib, k, shp)
				if not cc then
					add(cx, "error", pos, conn_where(c) .. "iblock type '" .. c.type .. "': unknown config '" .. k .. "'",
						config_subject(c, k), "unknown-config")
				else
					check_config_value(cx, conn_where, c, pos, shp, cc, k, cfg[k])
				end
			end
		end
	end
end

-- Warns about the unconnected ports of block b the checks ask for.
local function check_unconnected(cx, b, checks)
	local proto = cx.idx.blocks[b.type]
	if not (proto and proto.kind == "cblock") then return end
	local cfg = cx.shapes[b.name] or NO_CONFIG
	for _, p in ipairs(proto.proto.ports or {}) do
		if port_exists(p, cfg) then
			for _, d in ipairs({ { "in", "unconn_inports", "input" }, { "out", "unconn_outports", "output" } }) do
				if p[d[1]] and checks[d[2]] and not cx.connected[b.name .. "." .. p.name .. "." .. d[1]] then
					add(cx, "warning", positions_of(b), "block '" .. b.name .. "' (" .. b.type .. "): " .. d[3]
						.. " port '" .. p.name .. "' is not connected", { block = b.name }, "unconnected-port")
				end
			end
		end
	end
end

-- What blockdiagram.chains needs of this module.
local CHAINS_API = { add = add, position = positions_of, find_config = find_config }

-- Checks the flat model against the catalog. opts: werror, checks (a set:
-- unconn_inports, unconn_outports, composable: the model is a
-- subsystem-to-be, its active blocks are reported), readable (path ->
-- whether the input file a file config names can be read; default: opened
-- and read here, relative to the working directory). Returns the
-- diagnostics.
function M.check(flat, catalog, opts)
	opts = opts or {}
	local checks = opts.checks or {}
	local unconn = checks.unconn_inports or checks.unconn_outports
	local cx = { flat = flat, idx = M.index(catalog), diags = {}, imports = {}, cfgs = {}, cfg_pos = {},
		readable = opts.readable or readable,
		shapes = {}, unresolved = {}, blocks = {}, connected = unconn and {} or nil }
	for _, i in ipairs(flat.imports or {}) do cx.imports[i] = true end
	for _, c in ipairs(flat.configurations or {}) do
		cx.cfgs[c.name] = c.config
		cx.cfg_pos[c.name] = positions_of(c) or {}
	end
	for _, b in ipairs(flat.blocks or {}) do
		cx.blocks[b.name] = b
		local proto = cx.idx.blocks[b.type]
		if proto and cx.cfgs[b.name] then
			cx.shapes[b.name], cx.unresolved[b.name] = shaping_config(cx, proto, cx.cfgs[b.name])
		end
	end

	for _, b in ipairs(flat.blocks or {}) do check_block(cx, b) end
	for _, c in ipairs(flat.connections or {}) do check_connection(cx, c) end

	for _, b in ipairs(flat.blocks or {}) do
		local proto = cx.idx.blocks[b.type]
		if proto and proto.active and b.from ~= "" then
			add(cx, "warning", positions_of(b), "block '" .. b.name .. "' (" .. b.type .. ") is active but declared in subsystem '"
				.. b.from .. "'; active blocks belong to deploy-time files", { block = b.name }, "active-in-subsystem")
		elseif proto and proto.active and checks.composable then
			add(cx, "warning", positions_of(b), "block '" .. b.name .. "' (" .. b.type .. ") is active but declared in the"
				.. " composition; bind it at deploy time instead, so that the system stays composable", { block = b.name },
				"active-in-composable")
		end
	end
	chains.check(cx, CHAINS_API)

	if unconn then
		for _, b in ipairs(flat.blocks or {}) do check_unconnected(cx, b, checks) end
	end
	if opts.werror then diag.promote(cx.diags) end
	return cx.diags
end

return M
