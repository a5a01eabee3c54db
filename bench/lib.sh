# bench/lib.sh: what the runtime cases share (sourced): a result row with
# the figure it is compared with, the median and spread of a list of
# numbers, and the machine's load. The machine is shared, so a figure is
# the median of several interleaved rounds of ours and its reference; the
# spread (lowest and highest round) says how far one round can be off.

# row BENCH METRIC VALUE UNIT REFERENCE [ROUNDS]: one JSON line;
# REFERENCE says what the figure is compared with (or that it is an
# absolute figure). ROUNDS (the values of the rounds, space-separated): the
# value is their median, and the row gets "rounds" and "spread" [low, high].
row() {
  local ref="${5//\\/\\\\}" extra=""
  ref="${ref//\"/\\\"}"
  if [ -n "${6:-}" ]; then
    # shellcheck disable=SC2086
    extra="$(printf '%s\n' $6 | sort -g | awk '{ v[NR] = $1 } END {
      printf ",\"rounds\":%d,\"spread\":[%.4g,%.4g]", NR, v[1], v[NR] }')"
  fi
  printf '{"bench":"%s","metric":"%s","value":%s,"unit":"%s","reference":"%s"%s}\n' \
    "$1" "$2" "$3" "$4" "$ref" "$extra"
}

# median V...: the median of the values (the mean of the middle two for an
# even count) with 4 significant digits; null for none.
median() {
  printf '%s\n' "$@" | sort -g | awk 'NF { v[++n] = $1 } END {
    if (n == 0) { print "null"; exit }
    m = (n % 2) ? v[(n + 1) / 2] : (v[n / 2] + v[n / 2 + 1]) / 2
    printf "%.4g\n", m }'
}

# ratio A B: A / B with 4 significant digits (null when B is 0).
ratio() {
  awk -v a="$1" -v b="$2" 'BEGIN { if (b == 0) print "null"; else printf "%.4g\n", a / b }'
}

# load_row BENCH: the 1-minute load average and the CPU count, as a row.
load_row() {
  local l
  read -r l _ </proc/loadavg
  row "$1" "load_average_1min" "$l" "runnable tasks ($(nproc) CPUs)" "none: the machine's load while the case ran"
}
