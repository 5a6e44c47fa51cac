#!/bin/sh
# Downloads a detector model listed in models/manifest.json into DIR/NAME and checks every file's
# sha256; run it on a connected machine, then copy DIR/NAME to the device. Nothing is kept when a
# checksum does not match.
# usage: models/fetch_model.sh NAME DIR
set -eu
name=$1
dir=$2
here=$(cd "$(dirname "$0")" && pwd)
entry=$(python3 -c 'import json,sys; m=[e for e in json.load(open(sys.argv[1]))["models"] if e["name"]==sys.argv[2]]; print(json.dumps(m[0]) if m else "")' "$here/manifest.json" "$name")
[ -n "$entry" ] || { echo "fetch_model: no model '$name' in $here/manifest.json" >&2; exit 2; }
url=$(echo "$entry" | python3 -c 'import json,sys; print(json.load(sys.stdin)["url"])')
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "$entry" | python3 -c 'import json,sys; [print(f["name"], f["sha256"]) for f in json.load(sys.stdin)["files"].values()]' | while read -r file sum; do
  case "$url" in
    *.onnx|*.weights|*.cfg) src=$(dirname "$url")/$file ;;
    *github.com*/tree/*) src=$(echo "$url" | sed 's#github.com/\([^/]*\)/\([^/]*\)/tree/#raw.githubusercontent.com/\1/\2/#')/$file ;;
    *) src=$url/$file ;;
  esac
  echo "fetch_model: $src"
  curl -fL --retry 3 -o "$tmp/$file" "$src"
  echo "$sum  $tmp/$file" | sha256sum -c - >/dev/null || { echo "fetch_model: $file: checksum does not match the manifest" >&2; exit 1; }
done
mkdir -p "$dir/$name"
cp "$tmp"/* "$dir/$name/"
echo "fetch_model: $name verified and installed in $dir/$name"
