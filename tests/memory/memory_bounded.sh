# `jamscope analyse` of a large dump keeps a bounded working set: a dump of PARTICLES,
# PARTICLE_FRAMES, CONTACT_FRAMES x CONTACTS_PER_FRAME (write_big_dump) is analysed under
# /usr/bin/time, and its peak resident memory must stay below MAX_SHARE of the file size.
#   memory_bounded.sh WRITER JAMSCOPE DIR MAX_SHARE PARTICLES PARTICLE_FRAMES CONTACT_FRAMES CONTACTS_PER_FRAME
set -u
writer=$1; jamscope=$2; dir=$3; share=$4; shift 4
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$dir" && mkdir -p "$dir" || exit 1
t0=$(date +%s%N)
"$writer" "$dir/big.h5" "$@" || fail "writing the dump"
t1=$(date +%s%N)
bytes=$(stat -c %s "$dir/big.h5")
/usr/bin/time -v "$jamscope" analyse "$dir/big.h5" --out "$dir/analysis" > "$dir/analyse.txt" 2> "$dir/time.txt" ||
  { cat "$dir/analyse.txt" "$dir/time.txt"; fail "analyse"; }
t2=$(date +%s%N)
rss_kb=$(grep "Maximum resident set size" "$dir/time.txt" | grep -o '[0-9]*$')
head -1 "$dir/analyse.txt"
awk -v b="$bytes" -v r="$rss_kb" -v s="$share" -v w="$(( (t1 - t0) / 1000000 ))" -v a="$(( (t2 - t1) / 1000000 ))" 'BEGIN {
  printf "dump %.3f GB (written in %.1f s), analyse peak RSS %.1f MB = %.2f %% of the file, %.1f s\n",
         b / 1e9, w / 1000, r * 1024 / 1e6, 100 * r * 1024 / b, a / 1000;
  exit !(r * 1024 < s * b) }' || fail "peak RSS above $share of the file"
rm -f "$dir/big.h5"
echo "PASS: bounded memory"
