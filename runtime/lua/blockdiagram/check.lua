-- Checks of a flat model against the block catalog (docs/catalog.md):
-- block types, imports, config names, value types and lengths (struct
-- fields too), port names, directions, types and lengths on both ends of
-- every connection with the catalog's dynamics, composability
-- (rules section 9).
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

-- A value's type name in messages ("null" for JSON null).
local function typename(v)
	if v == json_write.null then return "null" end
	return type(v)
end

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

local check_value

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

-- The prototype config that key k of a block with configuration cfg names
-- (counted configs as STEM0..STEM(n-1)), or nil.
local function find_config(proto, k, cfg)
	local c = proto.configs[k]
	if c then return c end
	for _, cc in ipairs(proto.counted) do
		local i = k:match("^" .. cc.name:gsub("%p", "%%%0") .. "(%d+)$")
		if i then
			local n = cfg[cc.count_config]
			if type(n) ~= "number" then n = 1 end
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
	if c.len_config and type(cfg[c.len_config]) == "number" then max = cfg[c.len_config] end
	return tname, c.min, max
end

-- Effective (type, len) of port p of a block with configuration cfg, for
-- direction dir ("in" or "out").
local function port_shape(p, dir, cfg)
	local d = p[dir]
	local tname, len = d.type, d.len or 1
	if p.type_config and type_set(cfg[p.type_config]) then tname = cfg[p.type_config] end
	if p.len_config and type(cfg[p.len_config]) == "number" then len = cfg[p.len_config] end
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

-- Checks the flat model against the catalog. opts: werror, checks (a set:
-- unconn_inports, unconn_outports). Returns the diagnostics.
function M.check(flat, catalog, opts)
	opts = opts or {}
	local flatten = require("blockdiagram.flatten")
	local positions = flatten.positions
	local idx = M.index(catalog)
	local diags = {}
	local function add(level, pos, msg) diags[#diags + 1] = diag.make(level, pos, msg) end
	local imports = {}
	for _, i in ipairs(flat.imports or {}) do imports[i] = true end
	local cfgs, cfg_pos = {}, {}
	for _, c in ipairs(flat.configurations or {}) do
		cfgs[c.name] = c.config
		cfg_pos[c.name] = positions[c] or {}
	end
	local blocks = {}
	for _, b in ipairs(flat.blocks or {}) do blocks[b.name] = b end

	local function check_config_value(where, pos, cfg, c, k, v)
		local tname, min, max = config_shape(c, cfg)
		if type(tname) ~= "string" then return end -- its type_config has a bad value, reported there
		if type(v) == "string" and v:sub(1, 1) == "&" then
			local nc = flat.node_configurations and flat.node_configurations[v:sub(2)]
			if not nc then return end -- flatten reports it
			if nc.type ~= tname then
				add("error", pos, where .. "config '" .. k .. "': node configuration '" .. v .. "' is of type '"
					.. nc.type .. "', expected '" .. tname .. "'")
				return
			end
			v = nc.config
		end
		if c.type_config and not idx.types[tname] then
			add("error", pos, where .. "config '" .. k .. "': unknown type '" .. tname .. "' (from '" .. c.type_config .. "')")
			return
		end
		local p = check_value(idx, v, tname, min, max, "")
		if p then add("error", pos, where .. "config '" .. k .. "': " .. p) end
	end

	for _, b in ipairs(flat.blocks or {}) do
		local pos = positions[b]
		local proto = idx.blocks[b.type]
		local cfg = cfgs[b.name] or {}
		if not proto then
			add("error", pos, "block '" .. b.name .. "': unknown block type '" .. b.type .. "'")
		else
			local where = "block '" .. b.name .. "' (" .. b.type .. "): "
			if proto.module and not imports[proto.module] then
				add("error", pos, where .. "module '" .. proto.module .. "' is not imported")
			end
			for _, k in ipairs(sorted_keys(cfg)) do
				local kpos = cfg_pos[b.name][k] or pos
				local c = find_config(proto, k, cfg)
				if not c then
					add("error", kpos, where .. "unknown config '" .. k .. "'")
				elseif c.type_config and not type_set(cfg[c.type_config]) then
					add("error", kpos, where .. "config '" .. k .. "' needs '" .. c.type_config .. "' to be set")
				else
					check_config_value(where, kpos, cfg, c, k, cfg[k])
				end
			end
			local req = {}
			for name, c in pairs(proto.configs) do
				if (c.min or 0) >= 1 and not c.type_config and cfg[name] == nil then req[#req + 1] = name end
			end
			table.sort(req)
			for _, name in ipairs(req) do
				add("error", pos, where .. "required config '" .. name .. "' is not set")
			end
		end
	end

	local connected = {}
	for _, c in ipairs(flat.connections or {}) do
		local pos = positions[c]
		local src = c.src ~= json_write.null and c.src or nil
		local tgt = c.tgt ~= json_write.null and c.tgt or nil
		local where = "connection '" .. (src or "nil") .. "' -> '" .. (tgt or "nil") .. "': "
		local shapes = {}
		local ok = true
		for _, e in ipairs({ { src, "out", "an output" }, { tgt, "in", "an input" } }) do
			local ref, dir = e[1], e[2]
			if ref and ok then
				local bname, pname = ref:match("^([^.]*)%.(.*)$")
				bname = bname or ref
				local b = blocks[bname]
				local proto = b and idx.blocks[b.type]
				if proto then
					local cfg = cfgs[bname] or {}
					if pname then
						local p = proto.ports[pname]
						if not p or not port_exists(p, cfg) then
							add("error", pos, where .. "block '" .. bname .. "' (" .. b.type .. ") has no port '" .. pname .. "'")
							ok = false
						elseif not p[dir] then
							add("error", pos, where .. "port '" .. ref .. "' is not " .. e[3])
							ok = false
						else
							local tname, len = port_shape(p, dir, cfg)
							shapes[#shapes + 1] = { ref = ref, type = tname, len = len }
							connected[bname .. "." .. pname .. "." .. dir] = true
						end
					elseif proto.kind ~= "iblock" then
						add("error", pos, where .. "block '" .. bname .. "' (" .. b.type .. ") is not an iblock")
						ok = false
					end
				end
			end
		end
		if ok and #shapes == 2 and (tostring(shapes[1].type) ~= tostring(shapes[2].type) or shapes[1].len ~= shapes[2].len) then
			shapes[1].type, shapes[2].type = tostring(shapes[1].type), tostring(shapes[2].type)
		end
		if ok and #shapes == 2 and (shapes[1].type ~= shapes[2].type or shapes[1].len ~= shapes[2].len) then
			add("error", pos, where .. "'" .. shapes[1].ref .. "' is " .. shapes[1].type .. "[" .. shapes[1].len
				.. "] but '" .. shapes[2].ref .. "' is " .. shapes[2].type .. "[" .. shapes[2].len .. "]")
			ok = false
		end
		if ok and c.type then
			local ib = idx.blocks[c.type]
			if not ib or ib.kind ~= "iblock" then
				add("error", pos, where .. "unknown iblock type '" .. c.type .. "'")
			else
				for _, k in ipairs(sorted_keys(c.config or {})) do
					local cc = find_config(ib, k, c.config)
					if not cc then
						add("error", pos, where .. "iblock type '" .. c.type .. "': unknown config '" .. k .. "'")
					else
						check_config_value(where, pos, c.config, cc, k, c.config[k])
					end
				end
			end
		end
	end

	for _, b in ipairs(flat.blocks or {}) do
		local proto = idx.blocks[b.type]
		if proto and proto.active and b.from ~= "" then
			add("warning", positions[b], "block '" .. b.name .. "' (" .. b.type .. ") is active but declared in subsystem '"
				.. b.from .. "'; active blocks belong to deploy-time files")
		end
	end

	local checks = opts.checks or {}
	if checks.unconn_inports or checks.unconn_outports then
		for _, b in ipairs(flat.blocks or {}) do
			local proto = idx.blocks[b.type]
			if proto and proto.kind == "cblock" then
				local cfg = cfgs[b.name] or {}
				for _, p in ipairs(proto.proto.ports or {}) do
					if port_exists(p, cfg) then
						for _, d in ipairs({ { "in", "unconn_inports", "input" }, { "out", "unconn_outports", "output" } }) do
							if p[d[1]] and checks[d[2]] and not connected[b.name .. "." .. p.name .. "." .. d[1]] then
								add("warning", positions[b], "block '" .. b.name .. "' (" .. b.type .. "): " .. d[3]
									.. " port '" .. p.name .. "' is not connected")
							end
						end
					end
				end
			end
		end
	end
	if opts.werror then diag.promote(diags) end
	return diags
end

return M
