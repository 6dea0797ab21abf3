#!/usr/bin/env bash
# A throwaway PostgreSQL cluster in one directory, for waverley-server's PostgreSQL store on one
# machine (scripts/cluster.sh, tests): it listens on 127.0.0.1 only, with its unix socket in DIR,
# its data in DIR/data and its log in DIR/postgres.log, and it has a superuser role `waverley`
# and a database `waverley`. Authentication is `trust` (no password): fit only for loopback on
# a machine whose users you trust, never for a database other machines can reach.
#   scripts/pg-cluster.sh start DIR [--port N] [--fast]
#       creates the cluster if DIR has none (initdb), starts it (a cluster already running is
#       left as it is), waits until pg_isready says it accepts connections, and prints its URI,
#       postgresql://waverley@127.0.0.1:PORT/waverley, alone on stdout. --port: default the
#       port of the last start, else a free one. --fast: fsync, synchronous_commit and
#       full_page_writes off, for tests (a crash of the machine may corrupt the cluster);
#       without it, PostgreSQL's durable defaults. Both apply to this start.
#   scripts/pg-cluster.sh stop DIR     stops it (pg_ctl stop -m fast); nothing if not running
#   scripts/pg-cluster.sh url DIR      prints the URI of the cluster running in DIR
# initdb and postgres refuse to run as root: as root, the script runs them as the `postgres`
# system user (runuser) and gives it DIR, which its parent directories must let it reach. The
# binaries are taken from PG_BINDIR, else `pg_config --bindir`, else /usr/lib/postgresql/*/bin.
# Progress and errors go to stderr; exit 1 on failure, 2 on a usage error.
set -euo pipefail

die() { echo "pg-cluster: $*" >&2; exit 1; }
usage() { echo "pg-cluster: $* (see --help)" >&2; exit 2; }
note() { echo "pg-cluster: $*" >&2; }
help() { awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; }

# The directory holding initdb, pg_ctl, postgres, pg_isready and psql.
find_bindir() {
  local candidates=() d
  if [[ -n "${PG_BINDIR:-}" ]]; then
    [[ -x "$PG_BINDIR/initdb" ]] || die "no initdb in PG_BINDIR=$PG_BINDIR"
    candidates=("$PG_BINDIR")
  else
    command -v pg_config >/dev/null && candidates+=("$(pg_config --bindir)")
    command -v initdb >/dev/null && candidates+=("$(dirname "$(command -v initdb)")")
    # Debian keeps the server binaries off PATH, one directory per major version: newest first.
    while IFS= read -r d; do candidates+=("$d"); done < <(
      compgen -G '/usr/lib/postgresql/*/bin' | sort -t/ -k4,4 -rn)
  fi
  for d in "${candidates[@]}"; do
    if [[ -x "$d/initdb" && -x "$d/pg_ctl" && -x "$d/postgres" ]]; then
      for tool in pg_isready psql; do
        [[ -x "$d/$tool" ]] || die "no $tool in $d (the PostgreSQL client tools are missing)"
      done
      echo "$d"
      return
    fi
  done
  die "no initdb found (looked in ${candidates[*]:-PATH and /usr/lib/postgresql/*/bin}):" \
    "install the Debian package postgresql (scripts/install-deps.sh does), or set PG_BINDIR"
}

# Runs a PostgreSQL server program as the cluster's owner: as the postgres user when root.
as_owner() {
  if ((EUID == 0)); then
    (cd / && runuser -u postgres -- "$@")
  else
    "$@"
  fi
}

port_in_use() { (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }

# A port nothing listens on, below Linux's ephemeral range (32768-60999) so that outgoing
# connections do not take it meanwhile.
free_port() {
  local p
  for _ in $(seq 200); do
    p=$((20000 + RANDOM % 12768))
    port_in_use "$p" || { echo "$p"; return; }
  done
  die "found no free port in 20000-32767"
}

is_running() { as_owner "$bindir/pg_ctl" status -D "$data" >/dev/null 2>&1; }

# The port of the running cluster: the fourth line of postmaster.pid.
running_port() { sed -n 4p "$data/postmaster.pid"; }

uri() { echo "postgresql://waverley@127.0.0.1:$1/waverley"; }

# Writes stdin to the file, owned by the cluster's owner.
write_owned() {
  cat >"$1"
  if ((EUID == 0)); then chown postgres:postgres "$1"; fi
  chmod 600 "$1"
}

# waverley.conf, included by postgresql.conf: the settings of this start.
write_settings() {
  local port="$1" fast="$2"
  {
    echo "# Written by scripts/pg-cluster.sh at each start (its options, not edits here, last)."
    echo "listen_addresses = '127.0.0.1'"
    echo "port = $port"
    echo "unix_socket_directories = '${dir//\'/\'\'}'"
    if $fast; then
      echo "# --fast: for tests only; a crash of the machine may lose or corrupt the cluster."
      echo "fsync = off"
      echo "synchronous_commit = off"
      echo "full_page_writes = off"
    fi
  } | write_owned "$data/waverley.conf"
}

cmd_start() {
  local port="" fast=false auto_port=false
  while [[ $# -gt 0 ]]; do
    case "$1" in
      --port)
        [[ $# -ge 2 && "$2" =~ ^[0-9]+$ && "$2" -ge 1 && "$2" -le 65535 ]] ||
          usage "--port needs a port number, 1-65535"
        port="$2"; shift 2 ;;
      --fast) fast=true; shift ;;
      *) usage "unknown option $1" ;;
    esac
  done
  [[ -z "$port" ]] || ! port_in_use "$port" ||
    die "port $port is taken (something listens on 127.0.0.1:$port)"
  if ((EUID == 0)); then
    id -u postgres >/dev/null 2>&1 ||
      die "initdb and postgres refuse to run as root, and there is no postgres user to run" \
        "them as (the Debian package postgresql-common creates it); run this as another user"
  fi
  mkdir -p "$dir"
  if ((EUID == 0)); then
    chown postgres:postgres "$dir"
    chmod 700 "$dir"
    runuser -u postgres -- test -w "$dir" -a -x "$dir" 2>/dev/null ||
      die "the postgres user cannot reach $dir: a parent directory is closed to it (a" \
        "mktemp -d directory has mode 0700: chmod 711 it), or choose a DIR it can reach"
  fi
  # The server's socket path must fit in sockaddr_un (107 bytes).
  ((${#dir} + 18 <= 107)) || die "DIR is too long for a unix socket path (at most 89 bytes): $dir"

  if [[ -f "$data/PG_VERSION" ]]; then
    local owner expected
    owner=$(stat -c %U "$data")
    if ((EUID == 0)); then expected=postgres; else expected=$(id -un); fi
    [[ "$owner" == "$expected" ]] ||
      die "$data belongs to $owner, not to $expected, the user PostgreSQL runs as here"
    if is_running; then
      [[ -n "$port" || $fast == true ]] &&
        note "already running, on port $(running_port): --port and --fast not applied"
      note "already running in $dir"
      uri "$(running_port)"
      return
    fi
    note "starting the existing cluster in $dir"
  else
    [[ -e "$data" && -n "$(ls -A "$data" 2>/dev/null)" ]] &&
      die "$data exists but holds no PostgreSQL cluster (no PG_VERSION)"
    note "creating a cluster in $data (initdb, $("$bindir/postgres" --version))"
    # trust: no password for anyone who can reach the server; it listens on loopback only.
    if ! as_owner "$bindir/initdb" -D "$data" -U waverley --auth=trust --no-locale -E UTF8 \
        >"$dir/initdb.log" 2>&1; then
      tail -n 20 "$dir/initdb.log" >&2
      die "initdb failed (log: $dir/initdb.log)"
    fi
    echo "include_if_exists = 'waverley.conf'" >>"$data/postgresql.conf"
  fi

  if [[ -z "$port" ]]; then
    port=$(sed -n 's/^port = \([0-9]*\)$/\1/p' "$data/waverley.conf" 2>/dev/null || true)
    if [[ -n "$port" ]] && port_in_use "$port"; then
      note "port $port of the last start is taken now: choosing another"
      port=""
    fi
    [[ -n "$port" ]] || { port=$(free_port); auto_port=true; }
  fi

  local attempt
  for attempt in 1 2 3 4 5; do
    write_settings "$port" "$fast"
    note "starting postgres on 127.0.0.1:$port (log: $dir/postgres.log)"
    if as_owner "$bindir/pg_ctl" -D "$data" -l "$dir/postgres.log" -w -t 60 start >&2; then
      break
    fi
    # A port found free may have been taken before postgres bound it: try another.
    if $auto_port && ((attempt < 5)) &&
        grep -q 'could not bind\|already in use' <(tail -n 5 "$dir/postgres.log"); then
      port=$(free_port)
      continue
    fi
    tail -n 20 "$dir/postgres.log" >&2
    die "postgres did not start (log: $dir/postgres.log)"
  done

  local ready=false
  for _ in $(seq 300); do
    if "$bindir/pg_isready" -q -h 127.0.0.1 -p "$port" -U waverley -d postgres; then
      ready=true
      break
    fi
    sleep 0.1
  done
  $ready || die "postgres started but pg_isready does not say it is ready after 30 s"

  local psql=("$bindir/psql" -X -q -v ON_ERROR_STOP=1 -h 127.0.0.1 -p "$port" -U waverley)
  if [[ -z "$("${psql[@]}" -d postgres -Atc "select 1 from pg_database where datname = 'waverley'")" ]]; then
    note "creating the database waverley"
    "${psql[@]}" -d postgres -c 'create database waverley' >/dev/null
  fi
  uri "$port"
}

cmd_stop() {
  [[ $# -eq 0 ]] || usage "stop takes no options"
  [[ -f "$data/PG_VERSION" ]] || die "no PostgreSQL cluster in $dir"
  if ! is_running; then
    note "not running in $dir"
    return
  fi
  note "stopping the cluster in $dir"
  as_owner "$bindir/pg_ctl" -D "$data" -m fast -w -t 60 stop >&2
}

cmd_url() {
  [[ $# -eq 0 ]] || usage "url takes no options"
  [[ -f "$data/PG_VERSION" ]] || die "no PostgreSQL cluster in $dir"
  is_running || die "the cluster in $dir is not running (start it: $0 start $dir)"
  uri "$(running_port)"
}

for arg in "$@"; do
  [[ "$arg" == -h || "$arg" == --help ]] && { help; exit 0; }
done
[[ $# -ge 2 ]] || usage "needs a command (start, stop or url) and DIR"
command="$1"
dir=$(realpath -m -- "$2")
shift 2
data="$dir/data"
case "$command" in
  start|stop|url) ;;
  *) usage "unknown command $command" ;;
esac
bindir=$(find_bindir)
"cmd_$command" "$@"
