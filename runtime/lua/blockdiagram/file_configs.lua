-- Configs that name an input file (catalog `"file": true`, the
-- kinematics' model): a relative value is resolved against the folder of
-- the file that set the winning value, as the loader reached that file, so
-- a subsystem carries its models with it (docs/composition-rules.md
-- section 4.9). The flat model holds the resolved path.
local check = require("blockdiagram.check")
local json_write = require("blockdiagram.json_write")
local loader = require("blockdiagram.loader")

local M = {}

-- Flat models whose values were resolved already (resolving twice would
-- join the folder twice).
local resolved = setmetatable({}, { __mode = "k" })

-- The recorded position of a flat element (blockdiagram.flatten requires
-- this module's users, so it is looked up when first needed).
local function positions_of(e)
	return require("blockdiagram.flatten").positions[e]
end

-- Whether v is a path to resolve: a non-empty string, not absolute, not a
-- node configuration "&name" (taken as written).
local function relative(v)
	return type(v) == "string" and v ~= "" and v:sub(1, 1) ~= "/" and v:sub(1, 1) ~= "&"
end

-- Value v as written in file `file`: the file's folder (as the loader
-- reached the file: a relative path stays relative) joined with v, normalized.
function M.join(file, v)
	local folder = file:match("^(.*/)") or ""
	return loader.normalize(folder .. v)
end

-- The file configs of block type typ, as a set of names (nil: none).
local function file_keys(idx, typ)
	local b = idx.blocks[typ]
	if not b then return nil end
	if b.file_keys == nil then
		local keys = false
		for name, c in pairs(b.configs) do
			if c.file then keys = keys or {}; keys[name] = true end
		end
		b.file_keys = keys
	end
	return b.file_keys or nil
end

-- The values of config (a flat config table) whose keys are file configs,
-- resolved; at(k) gives the position of key k's value. Returns config
-- itself when nothing changes, else a copy (a declared table may be shared
-- by the mounts of one file).
local function resolve_config(config, keys, at)
	local out = config
	for k in pairs(keys) do
		local v = config[k]
		local pos = relative(v) and at(k)
		if pos and pos.file then
			if out == config then
				out = {}
				for kk, vv in pairs(config) do out[kk] = vv end
			end
			out[k] = M.join(pos.file, v)
		end
	end
	return out
end

-- Resolves every file config of the flat model (block configurations and
-- connections' iblock configs) once, with the catalog's marks.
function M.resolve(flat, catalog)
	if resolved[flat] then return flat end
	resolved[flat] = true
	local idx = check.index(catalog)
	local types = {}
	for _, b in ipairs(flat.blocks or {}) do types[b.name] = b.type end
	for _, c in ipairs(flat.configurations or {}) do
		local keys = types[c.name] and file_keys(idx, types[c.name])
		if keys then
			local pos = positions_of(c) or {}
			c.config = resolve_config(c.config, keys, function(k) return pos[k] end)
		end
	end
	for _, c in ipairs(flat.connections or {}) do
		local keys = c.type and c.config and file_keys(idx, c.type)
		if keys and c.config ~= json_write.null then
			local pos = positions_of(c)
			c.config = resolve_config(c.config, keys, function() return pos end)
		end
	end
	return flat
end

return M
