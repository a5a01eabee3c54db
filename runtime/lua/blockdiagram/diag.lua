-- Diagnostics and source positions: the FILE:LINE rule of
-- docs/composition-rules.md section 0, computed lazily (text search is
-- only paid for when a diagnostic is reported).
local M = {}

local sources = {} -- file path -> contents (false: unreadable)

-- The contents of file (cached), or false when it cannot be read.
local function source(file)
	local s = sources[file]
	if s == nil then
		local f = io.open(file, "rb")
		s = f and f:read("*a") or false
		if f then f:close() end
		sources[file] = s
	end
	return s
end

-- Forgets cached file contents (files may change between two flattens)
-- and the positions made so far.
function M.reset()
	sources = {}
	interned = {}
end

-- The 1-based line of byte offset in s.
local function line_at(s, offset)
	local line = 1
	for _ in s:sub(1, offset - 1):gmatch("\n") do line = line + 1 end
	return line
end

-- The line rule: first line holding "anchor", else 'anchor', else the
-- first line holding bd.system, else 1.
function M.line_of(file, anchor)
	local s = source(file)
	if not s then return 1 end
	if anchor then
		local i = s:find('"' .. anchor .. '"', 1, true) or s:find("'" .. anchor .. "'", 1, true)
		if i then return line_at(s, i) end
	end
	local i = s:find("bd.system", 1, true)
	return i and line_at(s, i) or 1
end

-- Positions in Lua files: file -> anchor -> position. A position is never
-- changed once made, and a file mounted many times declares the same
-- elements again and again: one table per place, not one per mount.
local interned = {}
local NO_ANCHOR = {}

-- A position: { file, anchor } for Lua files, { file, jpath } for JSON.
function M.pos(file, anchor, jpath)
	if jpath ~= nil or file == nil or (anchor ~= nil and type(anchor) ~= "string") then
		return { file = file, anchor = anchor, jpath = jpath }
	end
	local in_file = interned[file]
	if not in_file then in_file = {}; interned[file] = in_file end
	local key = anchor == nil and NO_ANCHOR or anchor
	local p = in_file[key]
	if not p then p = { file = file, anchor = anchor }; in_file[key] = p end
	return p
end

-- "FILE:LINE" or "FILE: JPATH" (or nil) for a position.
function M.where(pos)
	if not pos or not pos.file then return nil end
	if pos.jpath then return pos.file .. ": " .. pos.jpath end
	return pos.file .. ":" .. M.line_of(pos.file, pos.anchor)
end

-- A diagnostic table for msg at pos (pos may be nil: no location).
function M.make(level, pos, msg)
	local d = { level = level, msg = msg }
	local where = M.where(pos)
	if pos and pos.file then
		d.file = pos.file
		if pos.jpath then d.jpath = pos.jpath else d.line = M.line_of(pos.file, pos.anchor) end
	end
	local lead = level == "warning" and "warning: " or ""
	d.text = where and (where .. ": " .. lead .. msg) or (lead .. msg)
	return d
end

-- Raises an error diagnostic (caught by bd.flatten).
function M.raise(pos, msg)
	error(M.make("error", pos, msg), 0)
end

-- A diagnostic for any value caught by pcall: our own tables pass, Lua
-- error strings (already "FILE:LINE: msg") become an error diagnostic.
function M.from_error(e)
	if type(e) == "table" and e.level then return e end
	local text = tostring(e)
	local file, line, msg = text:match("^(.-):(%d+): (.*)$")
	return { level = "error", file = file, line = tonumber(line), msg = msg or text, text = text }
end

-- True when the list of diagnostics holds an error.
function M.has_errors(diags)
	for _, d in ipairs(diags) do
		if d.level == "error" then return true end
	end
	return false
end

-- Turns warnings into errors (opts.werror).
function M.promote(diags)
	for i, d in ipairs(diags) do
		if d.level == "warning" then
			d = { level = "error", file = d.file, line = d.line, jpath = d.jpath, msg = d.msg,
				text = d.text:gsub(": warning: ", ": ", 1):gsub("^warning: ", "", 1) }
			diags[i] = d
		end
	end
	return diags
end

return M
