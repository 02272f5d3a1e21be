#!/usr/bin/env bash
# A private PostgreSQL server on loopback, for trying `dammp --store postgres://...` on one
# machine and for the PostgreSQL store's tests. No systemd needed: the server runs from a
# directory of its own and stops with `stop`.
#
#   scripts/postgres-local.sh start DIR [PORT]   start (creating it on first use) and
#                                                print its URL (also in DIR/url)
#   scripts/postgres-local.sh stop DIR           stop it
#
# Needs Debian's `postgresql` package (initdb and pg_ctl under /usr/lib/postgresql).
# The role `dammp` (password in DIR/url) may create databases, so tests can make one
# each. As root the server runs as the `postgres` user, which must be able to reach DIR.
set -euo pipefail

usage() { echo "usage: $0 start DIR [PORT] | stop DIR" >&2; exit 2; }
[ $# -ge 2 ] || usage
cmd=$1
dir=$(realpath -m "$2")
port=${3:-55432}

bin=$(ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V | tail -1 || true)
[ -n "$bin" ] && [ -x "$bin/initdb" ] || {
  echo "no PostgreSQL server here: install Debian's postgresql package" >&2
  exit 1
}

# initdb refuses to run as root: as root, the server belongs to the postgres user.
as_owner() {
  if [ "$(id -u)" -eq 0 ]; then runuser -u postgres -- "$@"; else "$@"; fi
}

case "$cmd" in
  start)
    mkdir -p "$dir/db" "$dir/sock"
    [ "$(id -u)" -eq 0 ] && chown postgres "$dir" "$dir/db" "$dir/sock"
    if [ ! -f "$dir/db/PG_VERSION" ]; then
      as_owner "$bin/initdb" -D "$dir/db" -U postgres --auth-local=trust \
        --auth-host=scram-sha-256 --no-sync >"$dir/initdb.log" 2>&1 || {
        cat "$dir/initdb.log" >&2
        exit 1
      }
    fi
    if ! as_owner "$bin/pg_ctl" -D "$dir/db" status >/dev/null 2>&1; then
      as_owner "$bin/pg_ctl" -D "$dir/db" -l "$dir/db/server.log" -w start \
        -o "-c listen_addresses=127.0.0.1 -p $port -k $dir/sock -c fsync=off" >/dev/null || {
        cat "$dir/db/server.log" >&2
        exit 1
      }
    fi
    if [ ! -f "$dir/url" ]; then
      password=$(od -An -N12 -tx1 /dev/urandom | tr -d ' \n')
      psql=(as_owner "$bin/psql" -q -h "$dir/sock" -p "$port" -U postgres -v ON_ERROR_STOP=1)
      "${psql[@]}" -c "CREATE ROLE dammp LOGIN CREATEDB PASSWORD '$password'"
      "${psql[@]}" -c "CREATE DATABASE dammp OWNER dammp"
      echo "postgres://dammp:$password@127.0.0.1:$port/dammp" >"$dir/url"
    fi
    cat "$dir/url"
    ;;
  stop)
    [ -f "$dir/db/PG_VERSION" ] || { echo "no server in $dir" >&2; exit 1; }
    as_owner "$bin/pg_ctl" -D "$dir/db" -m fast -w stop >/dev/null
    ;;
  *) usage ;;
esac
