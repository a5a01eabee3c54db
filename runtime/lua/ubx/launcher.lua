-- ubx/launcher.lua: ubx-launch's logic: options, loading and checking the
-- model (blockdiagram), instantiating it (ubx.system), running it until a
-- signal or the -t timeout, and stopping it again. main(args) returns the
-- process exit code; the C host (runtime/launcher/ubx-launch.c) provides
-- the global `ubx_launch_host` (wait, drain, signalled, version).
local M = {}

local USAGE = [[
usage: ubx-launch -c FILE[,FILE...] [options]
  -c FILE[,FILE...]  the system files (.usc or .json), merged left to right
                     (later files win); may be given more than once
  -a SPEC            add an active block, e.g.
                     'name=p1,type=ubx/ptrig,tgt=trig,config={period={sec=0,usec=1000}}'
                     (triggers tgt: chain0 = { { b = "#tgt" } }), merged like a later -c file
  -validate          check everything knowable without starting (exit 0: valid)
  -flatten           print the checked flat model as canonical JSON and exit
  -nostart           create, configure and init, but do not start
  -t SECONDS         run for SECONDS, then stop (default: until SIGINT/SIGTERM)
  -loglevel N        the node's log level (0 EMERG .. 7 DEBUG; default 6)
  -luamem MB         the most memory the Lua code may use (default 1024)
  -s                 copy the log to stderr
  -mlockall          lock all memory before init (no page faults once running;
                     needs CAP_IPC_LOCK or a memlock limit that is large enough)
  -werror            treat warnings as errors
  -check LIST        extra checks: unconn_inports,unconn_outports,composable
  -h                 this help
  -version           the version
]]

local CHECKS = { unconn_inports = true, unconn_outports = true, composable = true }

-- One message on stderr, its control bytes escaped (a file's bytes quoted
-- in it cannot drive the terminal); a diagnostic is one line, the
-- launcher's own messages may have several.
local function eprint(s, one_line)
  io.stderr:write(require("blockdiagram.diag").printable(s, not one_line), "\n")
end

local function split_commas(s)
  local out = {}
  for part in s:gmatch("[^,]+") do out[#out + 1] = part end
  return out
end

-- Splits a -a SPEC at the commas outside braces and quotes.
local function split_spec(spec)
  local parts, depth, quote, cur = {}, 0, nil, {}
  for ch in spec:gmatch(".") do
    if quote then
      if ch == quote then quote = nil end
    elseif ch == '"' or ch == "'" then
      quote = ch
    elseif ch == "{" then
      depth = depth + 1
    elseif ch == "}" then
      depth = depth - 1
    end
    if ch == "," and depth == 0 and not quote then
      parts[#parts + 1] = table.concat(cur)
      cur = {}
    else
      cur[#cur + 1] = ch
    end
  end
  parts[#parts + 1] = table.concat(cur)
  return parts
end

-- Turns a -a SPEC into a system table. Returns nil and a message when the
-- spec is malformed.
function M.parse_active(spec)
  local f = {}
  for _, part in ipairs(split_spec(spec)) do
    local k, v = part:match("^%s*([%a_][%w_]*)%s*=(.*)$")
    if not k then return nil, string.format("-a: '%s' is not KEY=VALUE", part) end
    if k ~= "name" and k ~= "type" and k ~= "tgt" and k ~= "config" then
      return nil, string.format("-a: unknown key '%s' (name, type, tgt, config)", k)
    end
    f[k] = v
  end
  if not f.name or not f.type then return nil, "-a: name= and type= are required" end
  local config = {}
  if f.config then
    local chunk, err = loadstring("return " .. f.config, "=-a")
    if not chunk then return nil, "-a: config: " .. err end
    setfenv(chunk, {})
    local ok, val = pcall(chunk)
    if not ok then return nil, "-a: config: " .. tostring(val) end
    if type(val) ~= "table" then return nil, "-a: config must be a table" end
    config = val
  end
  if f.tgt then config.chain0 = config.chain0 or { { b = "#" .. f.tgt } } end
  local system = {
    imports = { (f.type:match("([^/]+)$")) },
    blocks = { { name = f.name, type = f.type } },
  }
  if next(config) ~= nil then system.configurations = { { name = f.name, config = config } } end
  return system
end

-- Parses the arguments. Returns the options or nil and a message.
function M.parse_args(args)
  local o = { files = {}, extra = {}, checks = {}, t = -1, loglevel = nil }
  local i = 1
  local function value(flag)
    i = i + 1
    if args[i] == nil then error({ usage = flag .. " needs a value" }, 0) end
    return args[i]
  end
  local ok, err = pcall(function()
    while i <= #args do
      local a = args[i]
      if a == "-c" then
        for _, f in ipairs(split_commas(value(a))) do o.files[#o.files + 1] = f end
      elseif a == "-a" then
        local sys, perr = M.parse_active(value(a))
        if not sys then error({ usage = perr }, 0) end
        o.extra[#o.extra + 1] = sys
      elseif a == "-validate" then o.validate = true
      elseif a == "-flatten" then o.flatten = true
      elseif a == "-nostart" then o.nostart = true
      elseif a == "-s" then o.drain = true
      elseif a == "-mlockall" then o.mlockall = true
      elseif a == "-werror" then o.werror = true
      elseif a == "-h" or a == "--help" or a == "-help" then o.help = true
      elseif a == "-version" or a == "--version" then o.version = true
      elseif a == "-t" then
        local s = value(a)
        o.t = tonumber(s)
        if not o.t or o.t < 0 then error({ usage = "-t: a number of seconds >= 0 expected, got '" .. s .. "'" }, 0) end
      elseif a == "-loglevel" then
        local s = value(a)
        o.loglevel = tonumber(s)
        if not o.loglevel or o.loglevel < 0 or o.loglevel > 7 or o.loglevel % 1 ~= 0 then
          error({ usage = "-loglevel: 0..7 expected, got '" .. s .. "'" }, 0)
        end
      elseif a == "-luamem" then
        local s = value(a)
        o.luamem = tonumber(s)
        if not o.luamem or o.luamem < 1 or o.luamem % 1 ~= 0 then
          error({ usage = "-luamem: a number of megabytes >= 1 expected, got '" .. s .. "'" }, 0)
        end
      elseif a == "-check" then
        for _, c in ipairs(split_commas(value(a))) do
          if not CHECKS[c] then error({ usage = "-check: unknown check '" .. c .. "' (unconn_inports, unconn_outports, composable)" }, 0) end
          o.checks[c] = true
        end
      else
        error({ usage = "unknown option '" .. a .. "'" }, 0)
      end
      i = i + 1
    end
  end)
  if not ok then
    if type(err) == "table" then return nil, err.usage end
    error(err, 0)
  end
  if not o.help and not o.version and #o.files == 0 and #o.extra == 0 then
    return nil, "no system given (-c FILE)"
  end
  return o
end

-- Prints the diagnostics, errors first, then warnings (each in the order
-- found, as usc-flatten does); returns the number of errors (warnings
-- count with -werror).
local function report(diags, werror)
  local errors, warnings = {}, {}
  for _, d in ipairs(diags or {}) do
    -- a diagnostic is { level = "error"|"warning", text = "FILE:LINE: msg", ... }
    if d.level == "error" then errors[#errors + 1] = d.text else warnings[#warnings + 1] = d.text end
  end
  for _, t in ipairs(errors) do eprint(t, true) end
  for _, t in ipairs(warnings) do eprint(t, true) end
  return #errors + (werror and #warnings or 0)
end

-- Where an element of the flat model was declared: bd.locate (the position
-- blockdiagram recorded), else the pinned line rule (blockdiagram.diag) over
-- the command-line files: the first that quotes the name (the fqn, else its
-- last component); else the first file's bd.system line.
local function make_locate(bd, files)
  local diag = require("blockdiagram.diag")
  local texts = {}
  local function quotes(f, anchor)
    if texts[f] == nil then
      local h = io.open(f, "r")
      texts[f] = h and h:read("*a") or false
      if h then h:close() end
    end
    local text = texts[f]
    return text and (text:find('"' .. anchor .. '"', 1, true) or text:find("'" .. anchor .. "'", 1, true))
  end
  return function(flat, kind, name, key)
    local where = bd.locate and bd.locate(flat, kind, name, key)
    if where then return where end
    local f0 = files[1] or "-a"
    if name then
      for _, a in ipairs({ name, (name:match("([^/]+)$")) }) do
        for _, f in ipairs(files) do
          if quotes(f, a) then return f .. ":" .. diag.line_of(f, a) end
        end
      end
    end
    return f0 .. ":" .. diag.line_of(f0, nil)
  end
end

local function has_error(diags, werror)
  for _, d in ipairs(diags or {}) do
    if d.level == "error" or werror then return true end
  end
  return false
end

-- Whether the flat model has a block type outside ubx/*, whose kind only
-- the catalog knows.
local function needs_catalog(flat)
  for _, b in ipairs(flat.blocks or {}) do
    if b.type:sub(1, 4) ~= "ubx/" then return true end
  end
  return false
end

-- Whether flattening again with the catalog could give another flat
-- model: bd.flatten uses the catalog only to classify block types (kind,
-- trigger, active: which blocks a dataflow schedule takes), so it can only
-- when the catalog classifies a type of the model otherwise than bd does
-- without one. flat, catalog: from bd.flatten and the core.
function M.catalog_changes(flat, catalog)
  local flatten = require("blockdiagram.flatten")
  local seen = {}
  for _, b in ipairs(flat.blocks or {}) do
    local t = b.type
    if not seen[t] then
      seen[t] = true
      local with, without = flatten.classify(catalog, t), flatten.classify(nil, t)
      if with.kind ~= without.kind or (not with.trigger) ~= (not without.trigger)
        or (not with.active) ~= (not without.active) then
        return true
      end
    end
  end
  return false
end

-- Runs fn(...) and turns a user error into (false, message); internal
-- errors propagate.
local function guard(system, fn, ...)
  local ok, err = pcall(fn, ...)
  if ok then return true end
  local is_user, msg = system.is_error(err)
  if is_user then return false, msg end
  error(err, 0)
end

-- Removes the log rings of nodes that are no longer running (a crash, a
-- SIGKILL) and says so; their queues are replaced when a ubx/mqueue of
-- this launch opens them (docs/mqueue.md). Only a launch that runs a node
-- does it: -flatten and -validate start nothing, so they change nothing
-- on the host and print nothing but their result (a script comparing
-- their output never sees another node's leftovers).
local function report_stale(host)
  if not host.remove_stale then return end
  for _, r in ipairs(host.remove_stale()) do
    eprint("ubx-launch: removed the log ring " .. r.name .. " of PID " .. r.pid .. ", which is no longer running")
  end
end

-- The collector keeps LuaJIT's default pace. Memory: Lua and the core
-- share the process's heap (ubx-launch.c), and the launcher collects at
-- the points where much of the heap has just become garbage (after
-- flattening and checking, after configuring, after connecting), so that
-- what comes next reuses it; with that, a lower pause gained nothing more
-- and cost time (docs/launcher.md, "Performance").
function M.main(args)
  local o, perr = M.parse_args(args)
  if not o then
    eprint("ubx-launch: " .. perr)
    io.stderr:write(USAGE)
    return 1
  end
  local host = rawget(_G, "ubx_launch_host") or {}
  if o.help then io.stdout:write(USAGE) return 0 end
  if o.version then print("ubx-launch " .. tostring(host.version or "?")) return 0 end

  if host.heap_limit then host.heap_limit(o.luamem or 1024) end
  if not (o.flatten or o.validate) then report_stale(host) end

  local bd = require("blockdiagram")
  -- While the files load and flatten, a signal ends the process at once
  -- (the usc code may never return to look at a flag), naming the file
  -- being loaded; nothing exists yet that needs cleaning up but, in the
  -- second flatten, the node's log ring, which the handler removes.
  local loader = require("blockdiagram.loader")
  local all_files = #o.files > 0 and table.concat(o.files, ",") or "-a"
  local loading_node
  local function loading(f) if host.loading then host.loading(f or all_files, loading_node) end end
  loader.on_file = loading
  loading(all_files)
  local flat, diags = bd.flatten(o.files, { extra = o.extra, werror = o.werror })
  if host.loading then host.loading(nil) end
  -- Warnings are printed once, from the flatten that counts, together with
  -- the catalog check's diagnostics: errors first (as usc-flatten prints
  -- them), so an error of the check is the first line after warnings of
  -- the flatten.
  if (not flat) or has_error(diags, o.werror) then
    report(diags, o.werror)
    return 1
  end

  local core = require("ubx.core")
  local system = require("ubx.system")
  local C = core.C
  local nd, nerr = core.node_create("ubx-launch")
  if not nd then eprint("ubx-launch: cannot create the node: " .. nerr) return 1 end
  if o.loglevel then C.ubx_node_set_loglevel(nd, o.loglevel) end
  local addr = core.addr(nd)
  local function drain()
    if o.drain and host.drain then host.drain(addr) end
  end
  -- After an error its warnings and errors in the log follow it (even
  -- without -s): a block's hook logs the reason it failed.
  local function finish(code, msg)
    if host.loading then host.loading(nil) end
    if msg then eprint(msg) end
    if host.drain and o.drain then
      host.drain(addr)
    elseif host.drain and code ~= 0 then
      host.drain(addr, C.UBX_LOGLEVEL_WARN)
    end
    C.ubx_node_destroy(nd)
    return code
  end

  -- An error before the check: its message, then the flatten's warnings.
  local function fail(msg)
    eprint(msg)
    report(diags, false)
    return finish(1)
  end

  local sys = system.new(nd, flat, { locate = make_locate(bd, o.files), null = bd.null,
                                     position = bd.position, where = bd.where })
  local ok, msg = guard(system, system.import, sys)
  if not ok then return fail(msg) end

  local cat_text, cerr = core.catalog_json(nd)
  if not cat_text then return fail("ubx-launch: " .. cerr) end
  -- decoded with the composition layer's own reader
  local catalog, jerr = require("blockdiagram.json_read").decode(cat_text)
  if not catalog then return fail("ubx-launch: block catalog: " .. jerr) end
  -- Schedules take block kinds from the catalog, which needs the imports,
  -- which need a flat model: when the model has types outside the standard
  -- set bd knows without one, flatten again with the catalog, unless the
  -- catalog classifies them as bd did (then the first flat model and its
  -- warnings are what the second flatten would give).
  if needs_catalog(flat) and M.catalog_changes(flat, catalog) then
    loading_node = addr
    loading(all_files)
    flat, diags = bd.flatten(o.files, { extra = o.extra, werror = o.werror, catalog = catalog })
    host.loading(nil)
    if not flat or has_error(diags, o.werror) then report(diags, o.werror) return finish(1) end
    sys.flat = flat
  end
  -- input files named by configs, relative to the file that set them (the
  -- flatten without the catalog could not tell which configs name files)
  require("blockdiagram.file_configs").resolve(flat, catalog)
  local cdiags = bd.check(flat, catalog, { werror = o.werror, checks = o.checks })
  for _, d in ipairs(cdiags) do diags[#diags + 1] = d end
  if report(diags, o.werror) > 0 then return finish(1) end
  -- A signal in a phase after loading is seen at the phase's end: the
  -- node is destroyed (whatever exists stopped and removed), exit 1.
  local function interrupted(phase)
    local sig = host.signalled and host.signalled()
    if sig then return finish(1, "ubx-launch: interrupted while " .. phase .. " " .. all_files .. " (" .. sig .. ")") end
  end
  if interrupted("checking") then return 1 end

  if o.flatten then
    -- the flatten's and the check's garbage first: the JSON text reuses it
    catalog, cat_text, diags, cdiags = nil, nil, nil, nil
    collectgarbage()
    io.stdout:write(bd.to_json(flat))
    return finish(0)
  end

  -- The garbage of flattening and checking freed before instantiating, so
  -- that the instantiation reuses it rather than growing the heap (Lua
  -- and the core share the process's heap, see ubx-launch.c). The catalog
  -- and the diagnostics are not needed any more.
  catalog, cat_text, diags, cdiags = nil, nil, nil, nil
  collectgarbage()
  -- Blocks, configs, connections: all in preinit, so that -validate sees
  -- every error the core would give without running any hook but on_config.
  ok, msg = guard(system, function()
    system.create(sys)
    system.configure(sys)
    -- The values are in the core now, and nothing after this looks at
    -- them (errors from here on are placed by block or connection): their
    -- memory goes to the core's connections and buffers (about 0.5 MB at
    -- 1,000 blocks).
    flat.configurations = nil
    -- Collected now: the collector's next cycle would come only after
    -- the connections are made (the heap has not grown by its pause yet).
    collectgarbage()
    system.connect(sys)
    -- The blocks and connections are made, and what errors after this
    -- need to place them, the instantiation keeps (their positions): the
    -- init hooks' buffers reuse the model's memory (about 0.5 MB).
    flat.blocks, flat.connections = nil, nil
    collectgarbage()
    if o.validate then system.check_required(sys) end
  end)
  if not ok then return finish(1, msg) end
  if interrupted("instantiating") then return 1 end
  drain()
  if o.validate then
    print(table.concat(o.files, ",") .. ": valid")
    return finish(0)
  end

  if o.mlockall then
    local locked, lerr = core.mlockall()
    if not locked then
      return finish(1, "ubx-launch: -mlockall: cannot lock the memory: " .. lerr ..
        " (raise the memlock limit: ulimit -l, LimitMEMLOCK= of the service)")
    end
  end
  ok, msg = guard(system, system.init, sys)
  if not ok then return finish(1, msg) end
  -- From here on a signal is the normal way to stop: host.wait returns at
  -- once, and the system stops and is cleaned up (exit 0).
  if not o.nostart then
    ok, msg = guard(system, system.start, sys)
    if not ok then return finish(1, msg) end
  end
  drain()
  if host.wait then host.wait(o.t, addr, o.drain) end
  system.stop(sys)
  return finish(0)
end

return M
