# shlib.sh -- what every shell test of the program starts and ends with.
# Sourced right after `set -u`:  . "$(dirname "$0")/shlib.sh" "$@"
# It takes the program from $1, makes a scratch directory $tmp that goes
# when the test exits, and gives fail (count a failure, say why) and
# finish (the one summary line, and the exit status the runner reads).
cablab=${1:?usage: $(basename "$0") CABLAB}
tmp=$(mktemp -d "/tmp/cablab-$(basename "$0" .sh)-XXXXXX")
trap 'rm -rf "$tmp"' EXIT
failed=0

fail() { echo "FAIL: $*"; failed=$((failed + 1)); }

finish() {
    if [ "$failed" -eq 0 ]; then echo "$(basename "$0" .sh): passed"; else echo "$(basename "$0" .sh): $failed failed"; fi
    exit $((failed > 0))
}
