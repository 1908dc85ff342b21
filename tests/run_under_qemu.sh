#!/bin/sh
# Runs a program on an emulated CPU: run_under_qemu.sh QEMU CPU PROGRAM [ARGS...].
# Exits 77 (ctest SKIP_RETURN_CODE) when qemu-x86_64 was not found at
# configure time, so the tests are reported as skipped rather than passed.
qemu="$1"
cpu="$2"
shift 2
case "$qemu" in
  ""|*NOTFOUND*)
    echo "qemu-x86_64 not found (install qemu-user); skipping the emulated-CPU test"
    exit 77 ;;
esac
if [ ! -x "$qemu" ]; then
  echo "$qemu is not executable; skipping the emulated-CPU test"
  exit 77
fi
"$qemu" -cpu "$cpu" "$@"
status=$?
# qemu reports a guest SIGILL itself ("Illegal instruction"); say which
# signal ended the program in any case, for the ctest log.
if [ "$status" -ge 128 ]; then
  echo "run_under_qemu.sh: $1 ended by signal $((status - 128)) on -cpu $cpu"
fi
exit "$status"
