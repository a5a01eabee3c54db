-- The usc composition language: loading, flattening and checking systems
-- (docs/composition-rules.md is the rule book). Stable entry points:
--
--   bd.system(t)              -> t   validates a system (FILE:LINE errors)
--   bd.load(path)             -> system, relative to the calling file,
--                                then UBX_USC_PATH
--   bd.flatten(files, opts)   -> flat, diags   (flat nil on error)
--       files: list of paths or "a.usc,b.usc" (later files win);
--       opts: catalog (table from bd.read_catalog), plugin_path (list),
--             plugin_timeout (s, default 10), usc_path (list), werror
--   bd.check(flat, catalog, opts) -> diags   (opts.werror)
--   bd.to_json(flat)          -> canonical JSON text with final newline
--   bd.read_catalog(path)     -> catalog, or nil and message
--   bd.has_errors(diags)      -> boolean
--   bd.position(flat_element) -> { file, anchor, jpath } or nil
--   bd.where(position)        -> "FILE:LINE" (or "FILE: JPATH") or nil
--   bd.locate(flat, kind, name, key) -> "FILE:LINE" (or "FILE: JPATH") of
--       an element of a flat model from bd.flatten, or nil; kind "import",
--       "block", "configuration" (key: a config key), "connection" (name:
--       src or tgt, key: tgt)
--
-- A diagnostic is { level = "error"|"warning", file, line (or jpath), msg,
-- text = "FILE:LINE: msg" }.
local check = require("blockdiagram.check")
local diag = require("blockdiagram.diag")
local flatten = require("blockdiagram.flatten")
local json_read = require("blockdiagram.json_read")
local json_write = require("blockdiagram.json_write")
local loader = require("blockdiagram.loader")
local system = require("blockdiagram.system")

local bd = {}

-- Validates t as a system declared in the file being loaded and marks it
-- as a system. Raises an error diagnostic ("FILE:LINE: PATH: problem").
function bd.system(t)
	local file = loader.current_file()
	if not file then
		local info = debug.getinfo(2, "S")
		file = info and info.short_src or "?"
	end
	local info = { file = file, json = false }
	if type(t) == "table" and t ~= json_write.null then system.mark(t, info) end
	system.normalize(t, { file = file, json = false, lbase = "", shallow = true })
	return t
end

bd.load = loader.load
bd.flatten = flatten.flatten
bd.check = check.check
bd.read_catalog = check.read_catalog
bd.has_errors = diag.has_errors
bd.null = json_write.null

function bd.to_json(flat)
	return json_write.encode(flat, nil, "\n")
end

function bd.position(e)
	return flatten.positions[e]
end

bd.where = diag.where

local located = setmetatable({}, { __mode = "k" })

-- Index of a flat model's elements by name, for bd.locate.
local function locate_index(flat)
	local idx = located[flat]
	if idx then return idx end
	idx = { block = {}, configuration = {}, connection = {} }
	for _, b in ipairs(flat.blocks or {}) do idx.block[b.name] = b end
	for _, c in ipairs(flat.configurations or {}) do idx.configuration[c.name] = c end
	for _, c in ipairs(flat.connections or {}) do
		local src = c.src ~= json_write.null and c.src or nil
		local tgt = c.tgt ~= json_write.null and c.tgt or nil
		idx.connection[(src or "") .. "\1" .. (tgt or "")] = c
		if src == nil then idx.connection[tgt .. "\1" .. tgt] = c end
	end
	located[flat] = idx
	return idx
end

function bd.locate(flat, kind, name, key)
	local pos
	if kind == "import" then
		local p = flatten.positions[flat.imports]
		pos = p and p[name]
	elseif kind == "connection" then
		local c = locate_index(flat).connection[(name or "") .. "\1" .. (key or "")]
		pos = c and flatten.positions[c]
	elseif kind == "configuration" then
		local c = locate_index(flat).configuration[name]
		local p = c and flatten.positions[c]
		pos = p and (p[key] or p[next(p)])
		if not pos then
			local b = locate_index(flat).block[name]
			pos = b and flatten.positions[b]
		end
	elseif kind == "block" then
		local b = locate_index(flat).block[name]
		pos = b and flatten.positions[b]
	end
	return pos and diag.where(pos) or nil
end

loader.module = bd
return bd
