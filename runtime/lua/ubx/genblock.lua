-- ubx-genblock: a block skeleton (source, CMakeLists.txt, test, usc) from a
-- name and its ports and configs, given on the command line or as a block
-- model (Lua or JSON, microblx's keys). docs/genblock.md describes both.
-- Everything is checked before a file is written: bad input is an error
-- naming the argument or FILE: JSON path, and nothing is created.
local M = {}

-- The basic types a generated block may use (ubx/block.h UBX_BASIC_TYPES):
-- type name -> accessor suffix.
local BASIC = {
	["char"] = "char", ["signed char"] = "schar", ["unsigned char"] = "uchar",
	["short"] = "short", ["unsigned short"] = "ushort", ["int"] = "int",
	["unsigned int"] = "uint", ["long"] = "long", ["unsigned long"] = "ulong",
	["long long"] = "longlong", ["unsigned long long"] = "ulonglong",
	["float"] = "float", ["double"] = "double", ["int8_t"] = "int8", ["uint8_t"] = "uint8",
	["int16_t"] = "int16", ["uint16_t"] = "uint16", ["int32_t"] = "int32",
	["uint32_t"] = "uint32", ["int64_t"] = "int64", ["uint64_t"] = "uint64",
	["size_t"] = "size", ["bool"] = "bool",
}
local MAX_LEN = 65536

local function basic_list()
	local names = {}
	for k in pairs(BASIC) do names[#names + 1] = k end
	table.sort(names)
	return table.concat(names, ", ")
end

local function is_ident(s)
	return type(s) == "string" and s:match("^[%a_][%w_]*$") ~= nil and #s <= 63
end

-- Raised errors are tables { msg = ... } so that the main program can tell
-- them from internal errors.
local function fail(fmt, ...)
	error({ msg = string.format(fmt, ...) }, 0)
end

-- Checks the model m (already in the shape below) and fills defaults;
-- `where(path)` names a place in the input for messages.
--   m = { name, type_name, doc, ports = { { name, dir = "in"|"out"|"inout",
--         type, len, doc } }, configs = { { name, type, len, doc } } }
local function check_model(m, where)
	if not is_ident(m.name) then
		fail("%s: block name %q: a C identifier expected (letters, digits, _; not starting with a digit)",
			where("name"), tostring(m.name))
	end
	m.type_name = m.type_name or ("ext/" .. m.name)
	if type(m.type_name) ~= "string" or not m.type_name:match("^[%w_]+/[%w_]+$") then
		fail("%s: %q: a block type name like ext/%s expected", where("type_name"), tostring(m.type_name), m.name)
	end
	m.doc = m.doc or ("the block " .. m.type_name)
	if type(m.doc) ~= "string" then fail("%s: a string expected", where("doc")) end
	local seen = {}
	for _, kl in ipairs({ { "ports", m.ports }, { "configs", m.configs } }) do
		local kind, list = kl[1], kl[2]
		seen[kind] = {}
		for i, e in ipairs(list) do
			local at = function(k) return where(kind .. "[" .. (i - 1) .. "]" .. (k and ("." .. k) or "")) end
			if not is_ident(e.name) then
				fail("%s: %q: a C identifier expected", at("name"), tostring(e.name))
			end
			if seen[kind][e.name] then fail("%s: %s is declared twice", at("name"), e.name) end
			seen[kind][e.name] = true
			if not BASIC[e.type] then
				fail("%s: unknown type %q (expected one of the basic types: %s)", at("type"), tostring(e.type), basic_list())
			end
			if type(e.len) ~= "number" or e.len % 1 ~= 0 or e.len < (kind == "configs" and 0 or 1) or e.len > MAX_LEN then
				fail("%s: %s: a whole number %d..%d expected", at("len"), tostring(e.len), kind == "configs" and 0 or 1, MAX_LEN)
			end
			if e.doc ~= nil and type(e.doc) ~= "string" then fail("%s: a string expected", at("doc")) end
		end
	end
	for _, p in ipairs(m.ports) do
		if seen.configs[p.name] then
			-- the info struct has a member per port and per config
			fail("%s: %s is both a port and a config", where("ports"), p.name)
		end
	end
	return m
end

-- "name:dir:type[:len],..." (types with spaces: "unsigned int").
local function parse_ports(text)
	local ports = {}
	for item in (text .. ","):gmatch("([^,]*),") do
		item = item:match("^%s*(.-)%s*$")
		if item ~= "" then
			local name, dir, ty, len = item:match("^([^:]*):([^:]*):([^:]*):?([^:]*)$")
			if not name then fail("--ports: %q: NAME:in|out|inout:TYPE[:LEN] expected", item) end
			if dir ~= "in" and dir ~= "out" and dir ~= "inout" then
				fail("--ports: %q: direction %q (expected in, out or inout)", item, dir)
			end
			local n = len == "" and 1 or tonumber(len)
			if not n then fail("--ports: %q: length %q is no number", item, len) end
			ports[#ports + 1] = { name = name, dir = dir, type = ty, len = n, doc = "" }
		end
	end
	return ports
end

-- "name:type[:len],...": len is the most values (0: any number, default 1).
local function parse_configs(text)
	local configs = {}
	for item in (text .. ","):gmatch("([^,]*),") do
		item = item:match("^%s*(.-)%s*$")
		if item ~= "" then
			local name, ty, len = item:match("^([^:]*):([^:]*):?([^:]*)$")
			if not name then fail("--configs: %q: NAME:TYPE[:LEN] expected", item) end
			local n = len == "" and (ty == "char" and 0 or 1) or tonumber(len)
			if not n then fail("--configs: %q: length %q is no number", item, len) end
			configs[#configs + 1] = { name = name, type = ty, len = n, doc = "" }
		end
	end
	return configs
end

-- A microblx-style block model (the table a model file returns, or JSON):
-- name, meta_data/doc, type_name, configurations { name, type_name, len,
-- doc }, ports { name, in_type_name, in_data_len, out_type_name,
-- out_data_len, doc }; port_cache, operations, license are accepted and
-- not used. `file` names it in messages.
function M.from_model(t, file)
	local function where(path) return file .. ": $." .. path end
	if type(t) ~= "table" then fail("%s: a block model (a table/object) expected", file) end
	local KNOWN = { name = 1, type_name = 1, doc = 1, meta_data = 1, configurations = 1, ports = 1,
		port_cache = 1, operations = 1, license = 1, types = 1 }
	for k in pairs(t) do
		if not KNOWN[k] then fail("%s: unknown key '%s'", where(tostring(k)), tostring(k)) end
	end
	if t.types ~= nil and next(t.types) ~= nil then
		fail("%s: struct types are not generated: use basic types (%s)", where("types"), basic_list())
	end
	local m = { name = t.name, type_name = t.type_name, doc = t.doc or t.meta_data, ports = {}, configs = {} }
	for _, kl in ipairs({ { "ports", t.ports or {} }, { "configurations", t.configurations or {} } }) do
		local key, list = kl[1], kl[2]
		if type(list) ~= "table" then fail("%s: a list expected", where(key)) end
		for i, e in ipairs(list) do
			local at = key .. "[" .. (i - 1) .. "]"
			if type(e) ~= "table" then fail("%s: an object expected", where(at)) end
			if key == "configurations" then
				for k in pairs(e) do
					if k ~= "name" and k ~= "type_name" and k ~= "len" and k ~= "doc" then
						fail("%s: unknown key '%s'", where(at .. "." .. tostring(k)), tostring(k))
					end
				end
				m.configs[i] = { name = e.name, type = e.type_name, doc = e.doc,
					len = e.len == nil and (e.type_name == "char" and 0 or 1) or e.len }
			else
				for k in pairs(e) do
					if not ({ name = 1, in_type_name = 1, in_data_len = 1, out_type_name = 1, out_data_len = 1, doc = 1 })[k] then
						fail("%s: unknown key '%s'", where(at .. "." .. tostring(k)), tostring(k))
					end
				end
				local ty, len, dir
				if e.in_type_name and e.out_type_name then
					if e.in_type_name ~= e.out_type_name or (e.in_data_len or 1) ~= (e.out_data_len or 1) then
						fail("%s: an in-and-out port needs one type and length for both", where(at))
					end
					ty, len, dir = e.in_type_name, e.in_data_len or 1, "inout"
				elseif e.in_type_name then
					ty, len, dir = e.in_type_name, e.in_data_len or 1, "in"
				elseif e.out_type_name then
					ty, len, dir = e.out_type_name, e.out_data_len or 1, "out"
				else
					fail("%s: in_type_name or out_type_name expected", where(at))
				end
				m.ports[i] = { name = e.name, type = ty, len = len, dir = dir, doc = e.doc }
			end
		end
	end
	return check_model(m, function(path)
		return where(path:gsub("^configs", "configurations"):gsub("%.type$", ".type_name"))
	end)
end

-- The model of the command-line form.
function M.from_args(name, ports, configs, type_name, doc)
	local m = { name = name, type_name = type_name, doc = doc,
		ports = parse_ports(ports or ""), configs = parse_configs(configs or "") }
	return check_model(m, function(path)
		if path == "name" then return "NAME" end
		if path:match("^ports") then return "--ports" end
		if path:match("^configs") then return "--configs" end
		return "--" .. path:gsub("_", "-")
	end)
end

-- Reads a model file: .json, or Lua (a chunk returning the model, which
-- may call block { ... } as microblx's models do; nothing else is in its
-- environment).
function M.read_model(path)
	if path:match("%.json$") then
		local v, err = require("blockdiagram.json_read").read_file(path)
		if err then fail("%s", err) end
		return M.from_model(v, path)
	end
	local f, err = io.open(path, "r")
	if not f then fail("%s: cannot read: %s", path, tostring(err)) end
	local text = f:read("*a")
	f:close()
	local chunk, perr = loadstring(text, "@" .. path)
	if not chunk then fail("%s", perr) end
	setfenv(chunk, { block = function(t) return t end })
	local ok, v = pcall(chunk)
	if not ok then fail("%s", tostring(v)) end
	return M.from_model(v, path)
end

-- ---- the generated files --------------------------------------------------

local function has_in(p) return p.dir == "in" or p.dir == "inout" end
local function has_out(p) return p.dir == "out" or p.dir == "inout" end

local function c_string(s)
	return '"' .. s:gsub('[\\"]', "\\%0"):gsub("\n", "\\n") .. '"'
end

local function ctype(t) return t == "bool" and "bool" or t end

local function source(m)
	local L = {}
	local function w(s) L[#L + 1] = s end
	w(string.format("/* %s.c: %s, %s. Generated by ubx-genblock: fill in the step. */", m.name, m.type_name, (m.doc:gsub("%*/", "* /"):gsub("\n", " "))))
	w("#include <stdbool.h>")
	w("#include <stdint.h>")
	w("#include <stdlib.h>")
	w("#include <string.h>")
	w("")
	w("#include <ubx/block.h>")
	w("")
	w("/* What the step needs, resolved once in init. */")
	w(string.format("struct %s_info {", m.name))
	for _, p in ipairs(m.ports) do
		w(string.format("\tubx_port_t *p_%s;", p.name))
		w(string.format("\t%s %s[%d]; /* the port's last value */", ctype(p.type), p.name, p.len))
	end
	for _, c in ipairs(m.configs) do
		w(string.format("\tconst %s *%s; /* config %s */", ctype(c.type), c.name, c.name))
		w(string.format("\tlong %s_len;", c.name))
	end
	if #m.ports == 0 and #m.configs == 0 then w("\tint unused;") end
	w("};")
	w("")
	w(string.format("static const ubx_proto_config_t %s_configs[] = {", m.name))
	for _, c in ipairs(m.configs) do
		w(string.format("\t{ .name = %s, .doc = %s, .type_name = %s, .max = %d },", c_string(c.name),
			c_string(c.doc or ""), c_string(c.type), c.len))
	end
	w("\t{ 0 },")
	w("};")
	w("")
	w(string.format("static const ubx_proto_port_t %s_ports[] = {", m.name))
	for _, p in ipairs(m.ports) do
		local parts = { ".name = " .. c_string(p.name), ".doc = " .. c_string(p.doc or "") }
		if has_in(p) then parts[#parts + 1] = string.format(".in_type_name = %s, .in_len = %d", c_string(p.type), p.len) end
		if has_out(p) then parts[#parts + 1] = string.format(".out_type_name = %s, .out_len = %d", c_string(p.type), p.len) end
		w("\t{ " .. table.concat(parts, ", ") .. " },")
	end
	w("\t{ 0 },")
	w("};")
	w("")
	w("/* Reads the configs and looks the ports up. */")
	w(string.format("static int %s_init(ubx_block_t *b)", m.name))
	w("{")
	w(string.format("\tstruct %s_info *inf = calloc(1, sizeof(*inf));", m.name))
	w("")
	w("\tif (!inf)")
	w("\t\treturn UBX_ENOMEM;")
	for _, c in ipairs(m.configs) do
		w(string.format("\tinf->%s_len = ubx_config_get_%s(b, %s, &inf->%s);", c.name, BASIC[c.type], c_string(c.name), c.name))
		w(string.format("\tif (inf->%s_len < 0) {", c.name))
		w(string.format("\t\tint r = (int)inf->%s_len;", c.name))
		w("")
		w(string.format("\t\tubx_err(b, \"config %s: %%s\", ubx_strerror(r));", c.name))
		w("\t\tfree(inf);")
		w("\t\treturn r;")
		w("\t}")
	end
	for _, p in ipairs(m.ports) do
		w(string.format("\tinf->p_%s = ubx_port_get(b, %s);", p.name, c_string(p.name)))
	end
	w("\tb->private_data = inf;")
	w("\treturn UBX_OK;")
	w("}")
	w("")
	w("/* Reads every input into its value, writes every output's value. No")
	w(" * allocation, lock or system call here. */")
	w(string.format("static void %s_step(ubx_block_t *b)", m.name))
	w("{")
	w(string.format("\tstruct %s_info *inf = b->private_data;", m.name))
	w("")
	for _, p in ipairs(m.ports) do
		if has_in(p) then
			w(string.format("\tubx_port_read_%s(inf->p_%s, inf->%s, %d);", BASIC[p.type], p.name, p.name, p.len))
		end
	end
	w("\t/* compute here */")
	for _, p in ipairs(m.ports) do
		if has_out(p) then
			w(string.format("\tubx_port_write_%s(inf->p_%s, inf->%s, %d);", BASIC[p.type], p.name, p.name, p.len))
		end
	end
	w("\t(void)inf;")
	w("}")
	w("")
	w(string.format("static void %s_cleanup(ubx_block_t *b)", m.name))
	w("{")
	w("\tfree(b->private_data);")
	w("\tb->private_data = NULL;")
	w("}")
	w("")
	w(string.format("static const ubx_proto_t %s_proto = {", m.name))
	w("\t.name = " .. c_string(m.type_name) .. ",")
	w("\t.doc = " .. c_string(m.doc) .. ",")
	w("\t.kind = UBX_BLOCK_CBLOCK,")
	w(string.format("\t.ports = %s_ports,", m.name))
	w(string.format("\t.configs = %s_configs,", m.name))
	w(string.format("\t.init = %s_init,", m.name))
	w(string.format("\t.step = %s_step,", m.name))
	w(string.format("\t.cleanup = %s_cleanup,", m.name))
	w("};")
	w("")
	w("UBX_MODULE_EXPORT int ubx_module_init(ubx_node_t *nd)")
	w("{")
	w(string.format("\treturn ubx_proto_register(nd, &%s_proto);", m.name))
	w("}")
	return table.concat(L, "\n") .. "\n"
end

local function test_source(m)
	local L = {}
	local function w(s) L[#L + 1] = s end
	w(string.format("/* test_%s.c: %s through its life cycle (generated by ubx-genblock): every", m.name, m.type_name))
	w(" * config set, every input fed and every output read back through a")
	w(" * ubx/lfds_cyclic, one step. Extend it with what the step computes. */")
	w("#include <stdbool.h>")
	w("#include <stdint.h>")
	w("#include <stdio.h>")
	w("#include <stdlib.h>")
	w("#include <string.h>")
	w("")
	w("#include <ubx/block.h>")
	w("")
	w("#define CHECK(c) \\")
	w("\tdo { \\")
	w("\t\tif (!(c)) { \\")
	w("\t\t\tfprintf(stderr, \"%s:%d: check failed: %s\\n\", __FILE__, __LINE__, #c); \\")
	w("\t\t\texit(1); \\")
	w("\t\t} \\")
	w("\t} while (0)")
	w("")
	w("/* A ubx/lfds_cyclic for len elements of type, started. */")
	w("static ubx_block_t *buffer(ubx_node_t *nd, const char *name, const char *type, long len)")
	w("{")
	w("\tint err = 0;")
	w("\tubx_block_t *q = ubx_block_create(nd, \"ubx/lfds_cyclic\", name, &err);")
	w("")
	w("\tCHECK(q);")
	w("\tCHECK(ubx_config_set(q, \"type_name\", type, strlen(type) + 1) == 0);")
	w("\tCHECK(ubx_config_set(q, \"data_len\", &len, 1) == 0);")
	w("\tCHECK(ubx_block_init(q) == 0 && ubx_block_start(q) == 0);")
	w("\treturn q;")
	w("}")
	w("")
	w("/* len elements of type from (into) the iblock q. */")
	w("static long transfer(ubx_block_t *q, const char *type, void *p, size_t len, int write)")
	w("{")
	w("\tubx_data_t d = { .type = ubx_type_get(q->node, type), .len = len, .ptr = p };")
	w("")
	w("\tCHECK(d.type);")
	w("\tif (write) {")
	w("\t\tq->proto->write(q, &d);")
	w("\t\treturn (long)len;")
	w("\t}")
	w("\treturn q->proto->read(q, &d);")
	w("}")
	w("")
	w("int main(void)")
	w("{")
	w("\tint err = 0;")
	w(string.format("\tubx_node_t *nd = ubx_node_create(\"test_%s\", &err);", m.name))
	w("\tubx_block_t *b;")
	w("")
	w("\tCHECK(nd);")
	w("\tCHECK(ubx_module_load(nd, \"stdtypes\") == 0);")
	w("\tCHECK(ubx_module_load(nd, \"lfds_cyclic\") == 0);")
	w(string.format("\tCHECK(ubx_module_load(nd, %s) == 0);", c_string(m.name)))
	w(string.format("\tb = ubx_block_create(nd, %s, \"b\", &err);", c_string(m.type_name)))
	w("\tCHECK(b);")
	for _, c in ipairs(m.configs) do
		local n = c.len == 0 and 2 or c.len
		if c.type == "char" then
			w(string.format("\tCHECK(ubx_config_set(b, %s, \"x\", %d) == 0);", c_string(c.name), math.min(2, n)))
		else
			w("\t{")
			w(string.format("\t\t%s v[%d] = { 0 };", ctype(c.type), n))
			w("")
			w(string.format("\t\tCHECK(ubx_config_set(b, %s, v, %d) == 0);", c_string(c.name), n))
			w("\t}")
		end
	end
	w("\tCHECK(ubx_block_init(b) == 0);")
	for i, p in ipairs(m.ports) do
		if has_in(p) then
			w(string.format("\tubx_block_t *in%d = buffer(nd, \"in_%s\", %s, %d);", i, p.name, c_string(p.type), p.len))
			w(string.format("\tCHECK(ubx_port_connect_in(ubx_port_get(b, %s), in%d) == 0);", c_string(p.name), i))
		end
		if has_out(p) then
			w(string.format("\tubx_block_t *out%d = buffer(nd, \"out_%s\", %s, %d);", i, p.name, c_string(p.type), p.len))
			w(string.format("\tCHECK(ubx_port_connect_out(ubx_port_get(b, %s), out%d) == 0);", c_string(p.name), i))
		end
	end
	w("\tCHECK(ubx_block_start(b) == 0);")
	for i, p in ipairs(m.ports) do
		if has_in(p) then
			w("\t{")
			w(string.format("\t\t%s v[%d] = { 0 };", ctype(p.type), p.len))
			w("")
			w(string.format("\t\ttransfer(in%d, %s, v, %d, 1);", i, c_string(p.type), p.len))
			w("\t}")
		end
	end
	w("\tCHECK(ubx_cblock_step(b) == 0);")
	for i, p in ipairs(m.ports) do
		if has_out(p) then
			w("\t{")
			w(string.format("\t\t%s v[%d];", ctype(p.type), p.len))
			w("")
			w(string.format("\t\tCHECK(transfer(out%d, %s, v, %d, 0) == %d); /* the step wrote it */", i, c_string(p.type), p.len, p.len))
			w("\t}")
		end
	end
	w("\tCHECK(ubx_block_stop(b) == 0);")
	w("\tCHECK(ubx_block_cleanup(b) == 0);")
	w("\tubx_node_destroy(nd);")
	w(string.format("\tputs(\"ok test_%s\");", m.name))
	w("\treturn 0;")
	w("}")
	return table.concat(L, "\n") .. "\n"
end

local function cmake(m)
	return table.concat({
		string.format("# The module %s (block %s) and its test, generated by ubx-genblock.", m.name, m.type_name),
		"# In the usc source tree (runtime/blocks/" .. m.name .. "/) the runtime's own",
		"# ubx_add_module builds it; out of tree find_package(ubx) gives it:",
		"#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<the runtime's prefix>",
		"#   cmake --build build && (cd build && ctest)",
		"cmake_minimum_required(VERSION 3.20)",
		"if(NOT COMMAND ubx_add_module)",
		"  project(" .. m.name .. " LANGUAGES C)",
		"  find_package(ubx 0.1 REQUIRED)",
		"  enable_testing()",
		"endif()",
		"ubx_add_module(" .. m.name .. " SOURCES " .. m.name .. ".c)",
		"ubx_add_c_test(test_" .. m.name .. " SOURCES test_" .. m.name .. ".c)",
		"",
	}, "\n")
end

local function lua_value(c)
	local n = c.len == 0 and 1 or c.len
	if c.type == "char" then return '"x"' end
	local v = c.type == "bool" and "false" or "0"
	if n == 1 then return v end
	local t = {}
	for i = 1, n do t[i] = v end
	return "{ " .. table.concat(t, ", ") .. " }"
end

local function usc(m)
	local L = {
		string.format("-- A system stepping %s (module %s) from a ubx/ptrig at 100 Hz,", m.type_name, m.name),
		"-- generated by ubx-genblock:",
		"--   UBX_MODULES=build/modules ubx-launch -c " .. m.name .. ".usc -t 1",
		'local bd = require("blockdiagram")',
		"",
		"return bd.system {",
		'  imports = { "stdtypes", "ptrig", "' .. m.name .. '" },',
		"  blocks = {",
		'    { name = "' .. m.name .. '", type = "' .. m.type_name .. '" },',
		'    { name = "ptrig", type = "ubx/ptrig" },',
		"  },",
		"  configurations = {",
	}
	if #m.configs > 0 then
		local parts = {}
		for _, c in ipairs(m.configs) do parts[#parts + 1] = c.name .. " = " .. lua_value(c) end
		L[#L + 1] = '    { name = "' .. m.name .. '", config = { ' .. table.concat(parts, ", ") .. " } },"
	end
	L[#L + 1] = '    { name = "ptrig", config = { period = { sec = 0, usec = 10000 }, chain0 = { { b = "#' .. m.name .. '" } } } },'
	L[#L + 1] = "  },"
	L[#L + 1] = "}"
	return table.concat(L, "\n") .. "\n"
end

-- The files of model m: { { name, text } ... }.
function M.files(m)
	return {
		{ m.name .. ".c", source(m) },
		{ "test_" .. m.name .. ".c", test_source(m) },
		{ "CMakeLists.txt", cmake(m) },
		{ m.name .. ".usc", usc(m) },
	}
end

-- Writes the files of m into dir (created; an existing non-empty dir only
-- with force). Returns the list of paths written.
function M.write(m, dir, force)
	local function sh(s) return "'" .. s:gsub("'", "'\\''") .. "'" end
	local probe = io.open(dir .. "/CMakeLists.txt", "r")
	if probe then
		probe:close()
		if not force then fail("%s: already holds a CMakeLists.txt (give --force to overwrite)", dir) end
	end
	if not os.execute("mkdir -p " .. sh(dir)) then fail("%s: cannot create the directory", dir) end
	local written = {}
	for _, f in ipairs(M.files(m)) do
		local path = dir .. "/" .. f[1]
		local out, err = io.open(path, "w")
		if not out then fail("%s: cannot write: %s", path, tostring(err)) end
		out:write(f[2])
		out:close()
		written[#written + 1] = path
	end
	return written
end

M.usage = [[
usage: ubx-genblock NAME [--ports SPEC] [--configs SPEC] [--type TYPE] [--doc TEXT] [-d DIR] [--force]
       ubx-genblock -m MODEL.lua|MODEL.json [-d DIR] [--force]
  NAME            the module (and C) name; the block type is ext/NAME unless --type
  --ports SPEC    NAME:in|out|inout:TYPE[:LEN],...   e.g. "x:in:double:3,y:out:double:3"
  --configs SPEC  NAME:TYPE[:LEN],... (LEN: most values, 0 any; default 1, char 0)
  -m MODEL        a block model (microblx's keys: name, meta_data, configurations,
                  ports with in_type_name/in_data_len/out_type_name/out_data_len)
  -d DIR          where to write (default ./NAME; -d runtime/blocks/NAME in the usc tree)
  --force         overwrite the files of an existing DIR
TYPE is a basic type (double, int32_t, unsigned int, char, ...).
Writes DIR/NAME.c, DIR/test_NAME.c, DIR/CMakeLists.txt, DIR/NAME.usc.
]]

-- The command line: returns the exit status.
function M.main(args)
	local opts, pos, i = {}, {}, 1
	local WITH_VALUE = { ["--ports"] = 1, ["--configs"] = 1, ["--type"] = 1, ["--doc"] = 1, ["-d"] = 1, ["-m"] = 1 }
	local ok, err = pcall(function()
		while i <= #args do
			local a = args[i]
			if a == "-h" or a == "--help" then
				io.stdout:write(M.usage)
				opts.help = true
				return
			elseif WITH_VALUE[a] then
				if args[i + 1] == nil then fail("%s needs a value", a) end
				if opts[a] then fail("%s given twice", a) end
				opts[a] = args[i + 1]
				i = i + 2
			elseif a == "--force" then
				opts.force = true
				i = i + 1
			elseif a:sub(1, 1) == "-" then
				fail("unknown option %s (ubx-genblock -h)", a)
			else
				pos[#pos + 1] = a
				i = i + 1
			end
		end
		local m
		if opts["-m"] then
			if #pos > 0 or opts["--ports"] or opts["--configs"] or opts["--type"] or opts["--doc"] then
				fail("-m MODEL takes the block from the model: no NAME, --ports, --configs, --type or --doc beside it")
			end
			m = M.read_model(opts["-m"])
		else
			if #pos ~= 1 then fail("one NAME expected (ubx-genblock -h)") end
			m = M.from_args(pos[1], opts["--ports"], opts["--configs"], opts["--type"], opts["--doc"])
		end
		local dir = opts["-d"] or m.name
		for _, path in ipairs(M.write(m, dir, opts.force)) do io.stdout:write(path, "\n") end
	end)
	if ok then return 0 end
	if type(err) == "table" and err.msg then
		io.stderr:write("ubx-genblock: ", err.msg, "\n")
		return 1
	end
	io.stderr:write("ubx-genblock: internal error: ", tostring(err), "\n")
	return 2
end

return M
