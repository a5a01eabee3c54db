-- The utils module as the runtime gives it to usc files: the pure helpers
-- of utils.lua (which the editor's sandbox runs too) and uutils' I/O
-- helpers, which only the runtime offers (a file read in the editor must
-- not run commands or touch files).
local utils = require("utils")

local M = setmetatable({}, { __index = utils })

-- The output of the shell command cmd without its final newline, then
-- what closing the pipe returns (LuaJIT: true or nil, "exit" or
-- "signal", the status). Raises an error when the shell cannot start.
function M.exec(cmd)
	local f, err = io.popen(cmd)
	if not f then error("exec: " .. tostring(err), 2) end
	local out = f:read("*a"):gsub("\n$", "")
	return out, f:close()
end

-- Whether the file fn can be opened for reading.
function M.file_exists(fn)
	local f = io.open(fn)
	if not f then return false end
	f:close()
	return true
end

-- Its arguments written to stderr, then a newline.
function M.stderr(...)
	io.stderr:write(...)
	io.stderr:write("\n")
end

-- Its arguments printed to stdout, as print does.
function M.stdout(...)
	local parts = {}
	for i = 1, select("#", ...) do parts[i] = tostring((select(i, ...))) end
	io.stdout:write(table.concat(parts, "\t"), "\n")
end

-- Its arguments printed on one line to stdout, tables written with tab2str,
-- separated by ", ".
function M.pp(...)
	local parts = {}
	for i = 1, select("#", ...) do parts[i] = utils.tab2str((select(i, ...))) end
	io.stdout:write(table.concat(parts, ", "), "\n")
end

return M
