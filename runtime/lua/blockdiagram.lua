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
	return json_write.encode(flat) .. "\n"
end

function bd.position(e)
	return flatten.positions[e]
end

loader.module = bd
return bd
