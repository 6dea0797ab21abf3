#!/usr/bin/env bash
# Several planning servers on one PostgreSQL database behind nginx, on loopback: a throwaway
# PostgreSQL cluster (scripts/pg-cluster.sh) in a temporary folder, N waverley-server replicas
# from BUILD/bin on free ports with --db pointing at it and --replica-id r1..rN, and nginx in
# front of them, rendered from deploy/nginx/waverley.conf.in. It generates its own tokens, waits
# until /healthz answers through nginx, prints the URL, the operator token, each replica's pid
# and port and the PostgreSQL URI, then waits for Ctrl-C or SIGTERM and tears it all down: the
# replicas get SIGTERM (they drain), nginx quits, PostgreSQL stops, the folder is removed. With
# --keep it leaves everything running and prints how to stop it. It builds nothing (build
# waverley-server first) and installs nothing (scripts/install-deps.sh installs nginx and
# PostgreSQL). Progress goes to stderr; a replica that exits early has its log shown.
#   scripts/cluster.sh [--build DIR] [--replicas N] [--port 8080] [--keep] [-- SERVER-OPTION...]
# --build: the build directory (default build); --replicas: default 2; --port: nginx's port on
# 127.0.0.1 (default 8080); options after -- go to every replica (e.g. -- --replan-rate 0).
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD
build=build
replicas=2
port=8080
keep=false
server_args=()

say() { echo "cluster: $*" >&2; }
die() { echo "cluster: $*" >&2; exit 1; }
usage() { echo "cluster: $* (see --help)" >&2; exit 2; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build) [[ $# -ge 2 ]] || usage "--build needs a directory"; build="$2"; shift 2 ;;
    --replicas) [[ $# -ge 2 ]] || usage "--replicas needs a number"; replicas="$2"; shift 2 ;;
    --port) [[ $# -ge 2 ]] || usage "--port needs a number"; port="$2"; shift 2 ;;
    --keep) keep=true; shift ;;
    --) shift; server_args=("$@"); break ;;
    -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
    *) usage "unknown option $1" ;;
  esac
done
[[ "$replicas" =~ ^[1-9][0-9]*$ && "$replicas" -le 64 ]] || usage "--replicas needs a number, 1-64"
[[ "$port" =~ ^[0-9]+$ && "$port" -ge 1 && "$port" -le 65535 ]] ||
  usage "--port needs a port number, 1-65535"

server=$(realpath -m -- "$build")/bin/waverley-server
[[ -x "$server" ]] ||
  die "no $server: build it first (scripts/configure.sh build -DCMAKE_BUILD_TYPE=Release &&" \
    "cmake --build build --target waverley-server), or pass --build DIR"
command -v nginx >/dev/null ||
  die "no nginx: install the Debian package nginx (scripts/install-deps.sh does)"
command -v curl >/dev/null || die "no curl: install the Debian package curl"
server_help=$("$server" --help 2>&1 || true)  # not piped into grep -q: pipefail, SIGPIPE
grep -qi postgresql <<<"$server_help" ||
  say "warning: $server --help does not mention postgresql: this build may not take --db" \
    "postgresql://... (nor --replica-id)"
port_in_use() { (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
! port_in_use "$port" || die "port $port is taken (something listens on 127.0.0.1:$port): pass --port N"

# Alive and not a zombie (a child that exited stays one until it is waited for).
alive() { [[ -e "/proc/$1" ]] && ! grep -q '^State:[[:space:]]*Z' "/proc/$1/status" 2>/dev/null; }

# Waits up to $1 s for the processes to end, then kills those left.
await_exit() {
  local seconds="$1" pid left
  shift
  for _ in $(seq $((seconds * 10))); do
    left=()
    for pid in "$@"; do alive "$pid" && left+=("$pid"); done
    ((${#left[@]})) || break
    sleep 0.1
  done
  for pid in "$@"; do
    if alive "$pid"; then
      echo "cluster: pid $pid still running after ${seconds} s: SIGKILL" >&2
      kill -KILL "$pid" 2>/dev/null || true
    fi
    wait "$pid" 2>/dev/null || true  # reaps a child; not one when run from stop.sh
  done
}

# Replicas first (SIGTERM: they drain and end their event streams; nginx passes new requests
# to those still serving), then nginx, then PostgreSQL, which the draining replicas still use.
# Only pids that still run the program they ran (stop.sh may be run long after, when a pid may
# name another process).
stop_all() {
  local pid live=()
  for pid in "${replica_pids[@]}"; do
    [[ "$(cat "/proc/$pid/comm" 2>/dev/null)" == waverley-server ]] && live+=("$pid")
  done
  if ((${#live[@]})); then
    echo "cluster: stopping the replicas (SIGTERM: they drain, up to 10 s)" >&2
    kill -TERM "${live[@]}" 2>/dev/null || true
    await_exit 20 "${live[@]}"
  fi
  if [[ -n "$nginx_pid" && "$(cat "/proc/$nginx_pid/comm" 2>/dev/null)" == nginx ]]; then
    echo "cluster: stopping nginx" >&2
    kill -QUIT "$nginx_pid" 2>/dev/null || true
    await_exit 15 "$nginx_pid"
  fi
  if [[ -f "$run/pg/data/PG_VERSION" ]]; then
    "$repo/scripts/pg-cluster.sh" stop "$run/pg" || true
  fi
}

run=$(mktemp -d /tmp/waverley-cluster.XXXXXX)
replica_pids=()
replica_ports=()
nginx_pid=""
up=false
cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  stop_all
  if $up; then
    rm -rf "$run"
    echo "cluster: stopped; $run removed" >&2
  else
    echo "cluster: stopped; logs kept in $run" >&2
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
say "run folder $run"
# As root, PostgreSQL runs as postgres and nginx's workers as nobody: both must pass through
# the folder (mktemp makes it 0700), not list it.
chmod 711 "$run"
mkdir -m 755 "$run/nginx"

operator=$(scripts/make-tokens.sh "$run")

say "starting PostgreSQL"
pg_uri=$(scripts/pg-cluster.sh start "$run/pg")

web=()
[[ -f web/dist/index.html ]] && web=(--web "$repo/web/dist")
# One after another, each once the last one listens: the first creates the schema.
for k in $(seq "$replicas"); do
  log="$run/r$k.log"
  say "starting replica r$k ($server, log $log)"
  # setsid: its own session, so that Ctrl-C reaches this script alone (which then stops the
  # processes in order) and a closed terminal does not stop a --keep cluster. Behind nginx
  # every connection comes from nginx's address: the per-client cap is raised to the total.
  setsid "$server" --tokens "$run/tokens.json" --host 127.0.0.1 --port 0 --db "$pg_uri" \
    --replica-id "r$k" --max-connections-per-client 2048 "${web[@]}" "${server_args[@]}" \
    >"$log" 2>&1 &
  pid=$!
  replica_pids+=("$pid")
  p=""
  for _ in $(seq 600); do
    p=$(sed -n 's/.*listening on port \([0-9]*\).*/\1/p' "$log")
    [[ -n "$p" ]] && break
    if ! alive "$pid"; then
      status=0
      wait "$pid" || status=$?
      echo "cluster: replica r$k exited during start-up (exit status $status); the end of $log:" >&2
      tail -n 20 "$log" | sed 's/^/  /' >&2
      exit 1
    fi
    sleep 0.1
  done
  if [[ -z "$p" ]]; then
    echo "cluster: replica r$k (pid $pid) does not listen after 60 s; the end of $log:" >&2
    tail -n 20 "$log" | sed 's/^/  /' >&2
    exit 1
  fi
  replica_ports+=("$p")
done

upstreams=""
for p in "${replica_ports[@]}"; do
  upstreams+="${upstreams:+$'\n    '}server 127.0.0.1:$p max_fails=1 fail_timeout=2s;"
done
shopt -u patsub_replacement 2>/dev/null || true  # bash 5.2: & in a replacement is literal
conf=$(<deploy/nginx/waverley.conf.in)
conf=${conf//@LISTEN@/127.0.0.1:$port}
conf=${conf//@UPSTREAMS@/$upstreams}
conf=${conf//@PREFIX@/$run/nginx}
printf '%s\n' "$conf" >"$run/nginx/nginx.conf"
nginx -t -q -p "$run/nginx" -c "$run/nginx/nginx.conf" 2>"$run/nginx/test.log" || {
  sed 's/^/  /' "$run/nginx/test.log" >&2
  die "nginx does not accept $run/nginx/nginx.conf"
}
say "starting nginx on 127.0.0.1:$port (config and logs in $run/nginx)"
setsid nginx -p "$run/nginx" -c "$run/nginx/nginx.conf" -g 'daemon off;' \
  >"$run/nginx/stderr.log" 2>&1 &
nginx_pid=$!
url="http://127.0.0.1:$port"
healthy=false
for _ in $(seq 300); do
  if curl -fsS -o /dev/null --max-time 2 "$url/healthz" 2>/dev/null; then
    healthy=true
    break
  fi
  alive "$nginx_pid" || break
  sleep 0.1
done
if ! $healthy; then
  alive "$nginx_pid" && what="does not answer 200 through nginx after 30 s" || what="nginx exited"
  echo "cluster: /healthz $what; the end of nginx's logs:" >&2
  tail -n 10 "$run/nginx/stderr.log" "$run/nginx/error.log" 2>/dev/null | sed 's/^/  /' >&2
  exit 1
fi
up=true

echo "waverley: $url (nginx pid $nginx_pid, round robin over $replicas replicas)"
echo "operator token: $operator  (asv-1's vehicle token in $run/vehicle.token)"
for i in "${!replica_pids[@]}"; do
  echo "replica r$((i + 1)): pid ${replica_pids[$i]}, http://127.0.0.1:${replica_ports[$i]}" \
    "(log $run/r$((i + 1)).log)"
done
echo "postgresql: $pg_uri (data and log in $run/pg)"
[[ ${#web[@]} -gt 0 ]] && echo "operator page: $url/"

if $keep; then
  # The teardown above, as a script of its own with this cluster's pids.
  # shellcheck disable=SC2016  # $run is expanded by stop.sh
  {
    echo '#!/usr/bin/env bash'
    echo "# Stops the cluster scripts/cluster.sh --keep started in $run, and removes the folder."
    echo 'set -uo pipefail'
    declare -p repo run replica_pids nginx_pid
    declare -f alive await_exit stop_all
    echo 'stop_all'
    echo 'rm -rf "$run"'
    echo 'echo "cluster: stopped; $run removed" >&2'
  } >"$run/stop.sh"
  chmod 755 "$run/stop.sh"
  trap - EXIT INT TERM
  echo "left running; stop it with: $run/stop.sh"
  exit 0
fi

say "running; Ctrl-C (or SIGTERM) stops it"
reported=()
while true; do
  sleep 1 &
  wait $! || true
  alive "$nginx_pid" || {
    tail -n 10 "$run/nginx/stderr.log" "$run/nginx/error.log" 2>/dev/null | sed 's/^/  /' >&2
    die "nginx (pid $nginx_pid) exited"
  }
  serving=0
  for i in "${!replica_pids[@]}"; do
    if alive "${replica_pids[$i]}"; then
      serving=$((serving + 1))
    elif [[ -z "${reported[$i]:-}" ]]; then
      reported[i]=1
      say "replica r$((i + 1)) (pid ${replica_pids[$i]}) exited; the end of its log:"
      tail -n 10 "$run/r$((i + 1)).log" | sed 's/^/  /' >&2
    fi
  done
  ((serving > 0)) || die "every replica exited"
done
