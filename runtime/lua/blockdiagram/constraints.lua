-- The declarative constraints of the block catalog (docs/catalog.md,
-- CHECK: range, one_of, length, order, unique, each optionally on a
-- struct field and under a `when` condition) checked on a config value.
-- The messages are the core's (runtime/src/constraint.c, which init
-- checks) and shared-schema's (src/constraints.ts), byte for byte.
local json_write = require("blockdiagram.json_write")

local M = {}

local num = json_write.number

-- The value of config c (catalog CONFIG) as the checks read it:
-- { n, elems, default } where default marks the declared default of an
-- unset value; nil when unset without a default. A string (char config)
-- is one element; an empty table is unset, as the launcher sets nothing.
local function read(c, v, tname)
	if type(v) == "table" and next(v) == nil then v = nil end
	if v == nil then
		if c == nil or c.default == nil then return nil end
		return { n = 1, elems = { c.default }, default = true }
	end
	if tname ~= "char" and type(v) == "table" and json_write.table_kind(v) == "array" then
		return { n = #v, elems = v }
	end
	return { n = 1, elems = { v } }
end

-- Element e (or its field) as a number, nil when it is none.
local function number_of(e, field)
	if field then
		if type(e) ~= "table" then return nil end
		e = e[field]
	end
	if type(e) == "boolean" then return e and 1 or 0 end
	if type(e) == "number" then return e end
	return nil
end

local function string_of(e, field)
	if field then
		if type(e) ~= "table" then return nil end
		e = e[field]
	end
	if type(e) == "string" then return e end
	return nil
end

-- "at [I].F: ", "at [I]: ", "at F: " or "" (indexes from 1).
local function at_text(n, i, field)
	if n > 1 and field then return "at [" .. i .. "]." .. field .. ": " end
	if n > 1 then return "at [" .. i .. "]: " end
	if field then return "at " .. field .. ": " end
	return ""
end

local function value_text(val, x)
	return (val.default and "default " or "") .. num(x)
end

local function range_ok(ck, x)
	if ck.or_zero and x == 0 then return true end
	if ck.nonzero and x == 0 then return false end
	if ck.min ~= nil then
		if ck.min_open then
			if not (x > ck.min) then return false end
		elseif not (x >= ck.min) then
			return false
		end
	end
	if ck.max ~= nil then
		if ck.max_open then
			if not (x < ck.max) then return false end
		elseif not (x <= ck.max) then
			return false
		end
	end
	return true
end

-- What a range accepts: "1..99", ">= 0", "> 0 and <= 1", "0 or >= 16384".
local function range_text(ck)
	local s = ck.or_zero and "0 or " or ""
	if ck.min ~= nil and ck.max ~= nil and not ck.min_open and not ck.max_open then
		s = s .. num(ck.min) .. ".." .. num(ck.max)
	else
		if ck.min ~= nil then s = s .. (ck.min_open and "> " or ">= ") .. num(ck.min) end
		if ck.max ~= nil then
			s = s .. (ck.min ~= nil and " and " or "") .. (ck.max_open and "< " or "<= ") .. num(ck.max)
		end
	end
	if ck.nonzero then
		s = s .. ((ck.min ~= nil or ck.max ~= nil) and " and not 0" or "a number other than 0")
	end
	return s
end

local kinds = {}

function kinds.range(ck, val, when)
	for i = 1, val.n do
		local x = number_of(val.elems[i], ck.field)
		if x and not range_ok(ck, x) then
			return at_text(val.n, i, ck.field) .. value_text(val, x) .. ", expected " .. range_text(ck) .. when
		end
	end
end

function kinds.one_of(ck, val, when)
	for i = 1, val.n do
		local s = string_of(val.elems[i], ck.field)
		if s then
			local found = false
			for _, a in ipairs(ck.values or {}) do
				if a == s then found = true end
			end
			if not found then
				local list = {}
				for j, a in ipairs(ck.values or {}) do list[j] = '"' .. a .. '"' end
				return at_text(val.n, i, ck.field) .. (val.default and "default " or "") .. '"' .. s
					.. '", expected one of ' .. table.concat(list, ", ") .. when
			end
		end
	end
end

-- The integer value of config name (set, else its default), or nil.
local function int_of(sib, name)
	local o = sib(name)
	if not o then return nil end
	return number_of(o.elems[1])
end

function kinds.length(ck, val, when, sib, tname)
	if val.default or tname == "char" then return nil end
	local n = val.n
	local one = ck.or_one and "1 or " or ""
	local values = n == 1 and "value" or "values"
	local one_ok = ck.or_one and n == 1
	if ck.multiple_of and ck.multiple_of > 0 and n % ck.multiple_of ~= 0 then
		return n .. " " .. values .. ", expected a multiple of " .. ck.multiple_of .. when
	end
	if ck.of then
		local m = int_of(sib, ck.of)
		if m and n ~= m and not one_ok then
			return n .. " " .. values .. ", expected " .. one .. ck.of .. " (" .. num(m) .. ")" .. when
		end
	end
	if ck.like then
		local o = sib(ck.like)
		if o and not o.default and o.n ~= n and not one_ok then
			return n .. " " .. values .. ", expected " .. one .. "as many as " .. ck.like .. " (" .. o.n .. ")" .. when
		end
	end
	return nil
end

local function order_pair(ck, val, i, x, y, label, when)
	local op
	if ck.not_above and x > y then op = "<="
	elseif ck.not_below and x < y then op = ">=" end
	if not op then return nil end
	return at_text(val.n, i, ck.field) .. value_text(val, x) .. ", expected " .. op .. " " .. label
		.. " (" .. num(y) .. ")" .. when
end

function kinds.order(ck, val, when, sib)
	local other = ck.not_above or ck.not_below
	if not other then return nil end
	if ck.field then
		for i = 1, val.n do
			local x, y = number_of(val.elems[i], ck.field), number_of(val.elems[i], other)
			if x and y then
				local p = order_pair(ck, val, i, x, y, other, when)
				if p then return p end
			end
		end
		return nil
	end
	local o = sib(other)
	local n, m = val.n, o and o.n or 0
	if n == 0 or m == 0 or (n ~= m and n ~= 1 and m ~= 1) then return nil end
	for i = 1, math.max(n, m) do
		local j = m == 1 and 1 or i
		local label = m > 1 and (other .. "[" .. j .. "]") or other
		local xi = n == 1 and 1 or i
		local x, y = number_of(val.elems[xi]), number_of(o.elems[j])
		if x and y then
			local p = order_pair(ck, val, xi, x, y, label, when)
			if p then return p end
		end
	end
	return nil
end

function kinds.unique(ck, val, when)
	for i = 2, val.n do
		local x = number_of(val.elems[i], ck.field)
		if x then
			for j = 1, i - 1 do
				if number_of(val.elems[j], ck.field) == x then
					return at_text(val.n, i, ck.field) .. value_text(val, x) .. ", expected no value twice (also at ["
						.. j .. "])" .. when
				end
			end
		end
	end
end

-- " (when C is "V")" when ck applies (always, without a condition), or
-- nil when its condition does not hold.
local function applies(ck, sib)
	local w = ck.when
	if not w then return "" end
	local o = sib(w.config)
	local s = o and string_of(o.elems[1])
	if not s then return nil end
	for _, a in ipairs(w["in"] or {}) do
		if a == s then return ' (when ' .. w.config .. ' is "' .. s .. '")' end
	end
	return nil
end

-- The configs a check reads besides its own (a field's sibling is not one).
local function names_read(ck)
	local other = not ck.field and (ck.not_above or ck.not_below) or nil
	return { ck.of, ck.like, other, ck.when and ck.when.config }
end

-- The first constraint of config c (catalog CONFIG; tname its effective
-- type) that value v breaks (nil: unset, its default is checked), as the
-- problem text after "config 'NAME': "; nil when all hold. configs maps
-- the block's other config names to their catalog CONFIG, cfg is the
-- block's configuration as its shapes read it ("&N" resolved), unresolved
-- the set of its keys whose "&N" does not resolve (a check reading one is
-- not made: that key's error is given there, rules section 9).
function M.problem(c, v, tname, configs, cfg, unresolved)
	local checks = c.checks
	if not checks or #checks == 0 then return nil end
	local val = read(c, v, tname)
	if not val then return nil end
	local function sib(name)
		local oc = configs[name]
		return read(oc, cfg[name], oc and oc.type)
	end
	for _, ck in ipairs(checks) do
		local when = applies(ck, sib)
		if when and unresolved then
			for _, name in pairs(names_read(ck)) do
				if unresolved[name] then when = nil end
			end
		end
		local f = when and kinds[ck.kind]
		local p = f and f(ck, val, when, sib, tname)
		if p then return p end
	end
	return nil
end

-- Whether config c has checks that an unset value is held to (it has a
-- default).
function M.checks_default(c)
	return c.default ~= nil and c.checks ~= nil and #c.checks > 0
end

return M
