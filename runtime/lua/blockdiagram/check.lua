-- Checks of a flat model against the block catalog (rules section 9).
local M = {}
function M.check() return {} end
function M.read_catalog() return nil, "todo" end
return M
