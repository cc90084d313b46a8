#!/usr/bin/env python3
"""Every hostile input through mcvolume-render: each case must exit 2 with a message naming the
problem ("mcvolume-render: error: ..." holding the expected words), within a time limit (no hang),
without a crash, leaving no output or partial file, and changing no existing file.

Usage: TestHostileInputs.py RENDERER [CASE-SUBSTRING]
The cases are built here, by class: MetaImage and NRRD headers, data files, environment maps,
JSON scenes, number flags and outputs. Prints one line per case and "N passed, M failed".
"""
import gzip
import hashlib
import json
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

RENDERER = sys.argv[1]
ONLY = sys.argv[2] if len(sys.argv) > 2 else ""
TIMEOUT = 60

CASES = []


def case(name, expect, args, files=None, mode=None):
    """files: {name: bytes or str}; mode: {name: chmod}."""
    CASES.append((name, expect, args, files or {}, mode or {}))


def mhd(**fields):
    """A MetaImage header: the defaults of a valid 4x4x4 uint8 volume, overridden by `fields`
    (None removes a field); ElementDataFile stays last."""
    base = [("ObjectType", "Image"), ("NDims", "3"), ("DimSize", "4 4 4"), ("ElementSpacing", "1 1 1"),
            ("ElementType", "MET_UCHAR"), ("ElementDataFile", "v.raw")]
    keys = [k for k, _ in base]
    values = dict(base)
    for k, v in fields.items():
        if k not in values:
            keys.insert(len(keys) - 1, k)
        values[k] = v
    return "".join("%s = %s\n" % (k, values[k]) for k in keys if values[k] is not None)


GOOD_RAW = bytes(range(64))
VOLUME_ARGS = ["--input", "v.mhd", "--iso", "10"]

# ---- MetaImage headers ------------------------------------------------------------------------
for v in ["0", "1", "2", "4", "-1", "abc", "99999999999999999999", "3.5", ""]:
    case("mhd-ndims-" + (v or "empty"), "3 dimensions are needed", VOLUME_ARGS,
         {"v.mhd": mhd(NDims=v), "v.raw": GOOD_RAW})
for v, expect in [("", "3 sizes are needed"), ("4 4", "3 sizes are needed"), ("4 4 4 4", "3 sizes are needed"),
                  ("0 4 4", "not a whole number"), ("-1 4 4", "not a whole number"), ("4 4 x", "not a whole number"),
                  ("4294967300 8 8", "not a whole number"), ("2147483648 1 1", "not a whole number"),
                  ("1e3 4 4", "not a whole number"), ("4.5 4 4", "not a whole number"),
                  ("18446744073709551615 4 4", "not a whole number"), ("4,4,4", "3 sizes are needed")]:
    case("mhd-dimsize-" + (v.replace(" ", "_") or "empty"), expect, VOLUME_ARGS,
         {"v.mhd": mhd(DimSize=v), "v.raw": GOOD_RAW})
for v in ["100000 100000 100000", "2000 2000 2000", "2147483647 2147483647 2147483647", "65536 65536 65536"]:
    case("mhd-bomb-" + v.split()[0], "memory limit|size overflows", VOLUME_ARGS, {"v.mhd": mhd(DimSize=v), "v.raw": GOOD_RAW})
case("mhd-bomb-behind-short-raw", "memory limit", VOLUME_ARGS,
     {"v.mhd": mhd(DimSize="2000 2000 2000", ElementType="MET_FLOAT"), "v.raw": b"\0" * 64})
for v in ["MET_LONG_LONG", "MET_ULONG_LONG", "MET_UINT", "MET_ULONG", "MET_LONG", "MET_STRING", "MET_OTHER",
          "MET_FLOAT_ARRAY", "float", "", "MET_UCHAR MET_UCHAR"]:
    case("mhd-type-" + (v.replace(" ", "_") or "empty"), "unsupported scalar type", VOLUME_ARGS,
         {"v.mhd": mhd(ElementType=v), "v.raw": GOOD_RAW * 8})
for v in ["0", "2", "3", "4", "18446744073709551615", "-1", "x", "1.5"]:
    case("mhd-channels-" + v, "components; one is needed", VOLUME_ARGS,
         {"v.mhd": mhd(ElementNumberOfChannels=v), "v.raw": GOOD_RAW * 4})
for v in ["0 1 1", "1 -2 1", "nan 1 1", "inf 1 1", "1 1", "1 1 1 1", "a b c", "1e400 1 1", "-0 1 1", "1 1 1x"]:
    case("mhd-spacing-" + v.replace(" ", "_"), "spacing must be positive and finite", VOLUME_ARGS,
         {"v.mhd": mhd(ElementSpacing=v), "v.raw": GOOD_RAW})
for v, expect in [("nan 0 0", "not a finite number"), ("1 2", "3 numbers are needed"), ("inf 0 0", "not a finite number"),
                  ("1e999 0 0", "not a finite number"), ("0 0 0 0", "3 numbers are needed")]:
    case("mhd-offset-" + v.replace(" ", "_"), expect, VOLUME_ARGS, {"v.mhd": mhd(Offset=v), "v.raw": GOOD_RAW})
for v, expect in [("1 0 0", "9 numbers are needed"), ("nan 0 0 0 1 0 0 0 1", "not a finite number"),
                  ("0 0 0 0 0 0 0 0 0", "singular"), ("1 0 0 1 0 0 0 0 1", "singular")]:
    case("mhd-matrix-" + v.replace(" ", "_")[:24], expect, VOLUME_ARGS,
         {"v.mhd": mhd(TransformMatrix=v), "v.raw": GOOD_RAW})
case("mhd-ascii-data", "ASCII voxels are not supported", VOLUME_ARGS, {"v.mhd": mhd(BinaryData="False"), "v.raw": GOOD_RAW})
case("mhd-byteorder-garbage", "True or False", VOLUME_ARGS, {"v.mhd": mhd(ElementByteOrderMSB="maybe"), "v.raw": GOOD_RAW})
case("mhd-compressed-garbage", "True or False", VOLUME_ARGS, {"v.mhd": mhd(CompressedData="yes"), "v.raw": GOOD_RAW})
case("mhd-compressed-not-zlib", "inflate", VOLUME_ARGS, {"v.mhd": mhd(CompressedData="True"), "v.raw": GOOD_RAW})
case("mhd-compressed-too-short", "inflate", VOLUME_ARGS,
     {"v.mhd": mhd(CompressedData="True"), "v.raw": zlib.compress(GOOD_RAW[:40])})
case("mhd-compressed-too-long", "inflate", VOLUME_ARGS,
     {"v.mhd": mhd(CompressedData="True"), "v.raw": zlib.compress(GOOD_RAW * 3)})
case("mhd-compressed-truncated-stream", "inflate", VOLUME_ARGS,
     {"v.mhd": mhd(CompressedData="True"), "v.raw": zlib.compress(GOOD_RAW)[:20]})
case("mhd-compressed-size-garbage", "positive number of bytes", VOLUME_ARGS,
     {"v.mhd": mhd(CompressedData="True", CompressedDataSize="-3"), "v.raw": zlib.compress(GOOD_RAW)})
for v in ["-5", "x", "1e3"]:
    case("mhd-headersize-" + v, "a number of bytes", VOLUME_ARGS, {"v.mhd": mhd(HeaderSize=v), "v.raw": GOOD_RAW})
case("mhd-headersize-past-end", "holds 0 bytes of voxels", VOLUME_ARGS, {"v.mhd": mhd(HeaderSize="1000"), "v.raw": GOOD_RAW})
case("mhd-no-datafile", "no ElementDataFile", VOLUME_ARGS, {"v.mhd": mhd(ElementDataFile=None), "v.raw": GOOD_RAW})
case("mhd-datafile-list", "lists and file patterns", VOLUME_ARGS, {"v.mhd": mhd(ElementDataFile="LIST"), "v.raw": GOOD_RAW})
case("mhd-datafile-pattern", "lists and file patterns", VOLUME_ARGS,
     {"v.mhd": mhd(ElementDataFile="slice%03d.raw 1 4 1"), "v.raw": GOOD_RAW})
case("mhd-datafile-self", "the header itself", VOLUME_ARGS, {"v.mhd": mhd(ElementDataFile="v.mhd")})
case("mhd-datafile-self-by-path", "the header itself", VOLUME_ARGS, {"v.mhd": mhd(ElementDataFile="./v.mhd")})
case("mhd-datafile-missing", "cannot open the data file", VOLUME_ARGS, {"v.mhd": mhd(ElementDataFile="nope.raw")})
case("mhd-datafile-directory", "cannot open the data file", VOLUME_ARGS, {"v.mhd": mhd(ElementDataFile="."), "v.raw": GOOD_RAW})
case("mhd-datafile-empty", "one data file is needed", VOLUME_ARGS, {"v.mhd": mhd(ElementDataFile=""), "v.raw": GOOD_RAW})
case("mhd-datafile-before-dims", "no DimSize before ElementDataFile", VOLUME_ARGS,
     {"v.mhd": "NDims = 3\nElementDataFile = v.raw\nDimSize = 4 4 4\nElementType = MET_UCHAR\n", "v.raw": GOOD_RAW})
case("mhd-datafile-before-type", "no ElementType before ElementDataFile", VOLUME_ARGS,
     {"v.mhd": "NDims = 3\nDimSize = 4 4 4\nElementDataFile = v.raw\n", "v.raw": GOOD_RAW})
case("mhd-line-without-equals", "is not 'Key = Value'", VOLUME_ARGS, {"v.mhd": "NDims 3\n" + mhd(), "v.raw": GOOD_RAW})
case("mhd-empty-header", "no ElementDataFile", VOLUME_ARGS, {"v.mhd": "", "v.raw": GOOD_RAW})
case("mhd-binary-garbage", "cannot read volume", VOLUME_ARGS, {"v.mhd": bytes(range(256)) * 8, "v.raw": GOOD_RAW})
case("mhd-short-raw", "holds 10 bytes of voxels; the header promises 64", VOLUME_ARGS, {"v.mhd": mhd(), "v.raw": GOOD_RAW[:10]})
case("mhd-short-raw-float", "holds 100 bytes of voxels; the header promises 256", VOLUME_ARGS,
     {"v.mhd": mhd(ElementType="MET_FLOAT"), "v.raw": b"\0" * 100})
case("mhd-empty-raw", "holds 0 bytes of voxels", VOLUME_ARGS, {"v.mhd": mhd(), "v.raw": b""})
case("mha-short-local", "bytes of voxels; the header promises 64", VOLUME_ARGS[:1] + ["v.mha"] + VOLUME_ARGS[2:],
     {"v.mha": mhd(ElementDataFile="LOCAL").encode() + GOOD_RAW[:30]})
case("mhd-nan-voxel", "NaN or infinite voxel", VOLUME_ARGS,
     {"v.mhd": mhd(DimSize="2 2 2", ElementType="MET_FLOAT"), "v.raw": struct.pack("<8f", 0, 1, 2, 3, float("nan"), 5, 6, 7)})
case("mhd-inf-voxel", "NaN or infinite voxel", VOLUME_ARGS,
     {"v.mhd": mhd(DimSize="2 2 2", ElementType="MET_DOUBLE"), "v.raw": struct.pack("<8d", 0, 1, 2, 3, 4, 5, float("-inf"), 7)})
case("mhd-one-voxel", "at least 2 along each axis", VOLUME_ARGS, {"v.mhd": mhd(DimSize="1 1 1"), "v.raw": GOOD_RAW[:1]})
case("mhd-single-slice", "at least 2 along each axis", VOLUME_ARGS, {"v.mhd": mhd(DimSize="4 4 1"), "v.raw": GOOD_RAW[:16]})
case("volume-unknown-extension", "unsupported volume format", ["--input", "v.png", "--iso", "1"], {"v.png": GOOD_RAW})
case("volume-directory", "cannot open volume file", ["--input", ".", "--iso", "1"])
case("volume-missing", "cannot open volume file", ["--input", "nope.mhd", "--iso", "1"])
case("vti-garbage", "cannot read volume", ["--input", "v.vti", "--iso", "1"], {"v.vti": "<VTKFile type='ImageData'><oops"})

# ---- NRRD ---------------------------------------------------------------------------------------


def nrrd(fields, data=b"", detached=False):
    """A NRRD header of `fields` (a list of (field, value); None drops a default) for a valid
    4x4x4 uint8 volume, attached to `data` unless detached."""
    base = [("type", "uint8"), ("dimension", "3"), ("sizes", "4 4 4"), ("encoding", "raw")]
    values = dict(base)
    order = [k for k, _ in base]
    for k, v in fields:
        if k not in values:
            order.append(k)
        values[k] = v
    text = "NRRD0004\n" + "".join("%s: %s\n" % (k, values[k]) for k in order if values[k] is not None)
    return text.encode() if detached else text.encode() + b"\n" + data


NRRD_ARGS = ["--input", "v.nrrd", "--iso", "10"]
NHDR_ARGS = ["--input", "v.nhdr", "--iso", "10"]
case("nrrd-no-magic", "not a NRRD file", NRRD_ARGS, {"v.nrrd": b"NRRX0004\n" + GOOD_RAW})
case("nrrd-magic-9", "not a NRRD file", NRRD_ARGS, {"v.nrrd": b"NRRD0009\ntype: uint8\n\n" + GOOD_RAW})
case("nrrd-empty", "not a NRRD file", NRRD_ARGS, {"v.nrrd": b""})
for v in ["2", "5", "1", "abc", "-3", "100000"]:
    case("nrrd-dimension-" + v, "a 3D volume is needed", NRRD_ARGS, {"v.nrrd": nrrd([("dimension", v)], GOOD_RAW)})
case("nrrd-4d-components", "3 components; one is needed", NRRD_ARGS,
     {"v.nrrd": nrrd([("dimension", "4"), ("sizes", "3 4 4 4"), ("kinds", "vector domain domain domain")], GOOD_RAW * 3)})
case("nrrd-4d-no-kinds", "2 components; one is needed", NRRD_ARGS,
     {"v.nrrd": nrrd([("dimension", "4"), ("sizes", "2 4 4 4")], GOOD_RAW * 2)})
for v, expect in [("4 4", "3 sizes are needed"), ("0 4 4", "not a whole number"), ("4 4 4 4", "3 sizes are needed"),
                  ("99999999999 4 4", "not a whole number"), ("4 x 4", "not a whole number")]:
    case("nrrd-sizes-" + v.replace(" ", "_"), expect, NRRD_ARGS, {"v.nrrd": nrrd([("sizes", v)], GOOD_RAW)})
case("nrrd-bomb", "memory limit", NRRD_ARGS, {"v.nrrd": nrrd([("sizes", "100000 100000 100000")], GOOD_RAW)})
for v in ["uint", "unsigned int", "int64", "uint64", "block", "long long", "", "float float"]:
    case("nrrd-type-" + (v.replace(" ", "_") or "empty"), "unsupported scalar type", NRRD_ARGS,
         {"v.nrrd": nrrd([("type", v)], GOOD_RAW * 8)})
for v in ["ascii", "text", "hex", "bzip2", "bz2", "zip"]:
    case("nrrd-encoding-" + v, "unsupported encoding", NRRD_ARGS, {"v.nrrd": nrrd([("encoding", v)], GOOD_RAW)})
case("nrrd-endian-middle", "little or big", NRRD_ARGS, {"v.nrrd": nrrd([("endian", "middle")], GOOD_RAW)})
for v in ["nan 1 1", "0 1 1", "-1 1 1", "1 1", "inf 1 1"]:
    case("nrrd-spacings-" + v.replace(" ", "_"), "spacing" if v != "1 1" else "3 spacings are needed", NRRD_ARGS,
         {"v.nrrd": nrrd([("spacings", v)], GOOD_RAW)})
for v, expect in [("(1,0,0) (0,1,0)", "3 vectors are needed"), ("(1,0,0) (0,1,0) (0,0,0)", "zero direction"),
                  ("(1,0) (0,1,0) (0,0,1)", "3 numbers are needed"), ("(nan,0,0) (0,1,0) (0,0,1)", "not a finite number"),
                  ("(1,0,0) (0,1,0) (0,0,1) (1,1,1)", "3 vectors are needed")]:
    case("nrrd-directions-" + v.replace(" ", "").replace("(", "").replace(")", "").replace(",", "")[:20], expect, NRRD_ARGS,
         {"v.nrrd": nrrd([("space dimension", "3"), ("space directions", v)], GOOD_RAW)})
case("nrrd-directions-parallel", "singular", NRRD_ARGS,
     {"v.nrrd": nrrd([("space dimension", "3"), ("space directions", "(1,0,0) (1,0,0) (0,0,1)")], GOOD_RAW)})
case("nrrd-origin-nan", "not a finite number", NRRD_ARGS, {"v.nrrd": nrrd([("space origin", "(nan,0,0)")], GOOD_RAW)})
case("nrrd-sizes-before-dimension", "'dimension' must come first", NRRD_ARGS,
     {"v.nrrd": b"NRRD0004\nsizes: 4 4 4\ndimension: 3\ntype: uint8\nencoding: raw\n\n" + GOOD_RAW})
# Kinds for three axes, then a fourth: once read past the kinds' end.
case("nrrd-dimension-twice", "'dimension' is given twice", NRRD_ARGS,
     {"v.nrrd": b"NRRD0004\ndimension: 3\nkinds: domain domain domain\ndimension: 4\ntype: uint8\n"
                b"sizes: 1 4 4 4\nencoding: raw\n\n" + GOOD_RAW})
case("nrrd-no-type", "has no 'type'", NRRD_ARGS, {"v.nrrd": nrrd([("type", None)], GOOD_RAW)})
case("nrrd-no-sizes", "has no 'sizes'", NRRD_ARGS, {"v.nrrd": nrrd([("sizes", None)], GOOD_RAW)})
case("nrrd-line-without-colon", "is not 'field: value'", NRRD_ARGS, {"v.nrrd": b"NRRD0004\ntype uint8\n\n" + GOOD_RAW})
case("nrrd-short-attached", "holds 10 bytes of voxels; the header promises 64", NRRD_ARGS, {"v.nrrd": nrrd([], GOOD_RAW[:10])})
case("nrrd-no-blank-line", "neither a 'data file'", NRRD_ARGS, {"v.nrrd": nrrd([], detached=True)})
case("nhdr-last-line-without-newline", "holds 0 bytes", NHDR_ARGS,
     {"v.nhdr": nrrd([("data file", "v.raw")], detached=True)[:-1], "v.raw": b""})
case("nhdr-datafile-missing", "cannot open the data file", NHDR_ARGS, {"v.nhdr": nrrd([("data file", "nope.raw")], detached=True)})
case("nhdr-datafile-self", "the header itself", NHDR_ARGS, {"v.nhdr": nrrd([("data file", "v.nhdr")], detached=True)})
case("nhdr-datafile-list", "lists and file patterns", NHDR_ARGS, {"v.nhdr": nrrd([("data file", "LIST")], detached=True)})
case("nhdr-datafile-pattern", "lists and file patterns", NHDR_ARGS,
     {"v.nhdr": nrrd([("data file", "slice%03d.raw 0 3 1")], detached=True)})
case("nhdr-short", "holds 20 bytes of voxels", NHDR_ARGS, {"v.nhdr": nrrd([("data file", "v.raw")], detached=True), "v.raw": GOOD_RAW[:20]})
case("nhdr-byteskip-past-end", "holds 0 bytes of voxels", NHDR_ARGS,
     {"v.nhdr": nrrd([("data file", "v.raw"), ("byte skip", "100")], detached=True), "v.raw": GOOD_RAW})
case("nhdr-byteskip-garbage", "a number of bytes", NHDR_ARGS,
     {"v.nhdr": nrrd([("data file", "v.raw"), ("byte skip", "-7")], detached=True), "v.raw": GOOD_RAW})
# The voxels hold one newline: the second skipped line runs to the end of the file.
case("nhdr-lineskip-past-end", "holds 0 bytes of voxels", NHDR_ARGS,
     {"v.nhdr": nrrd([("data file", "v.raw"), ("line skip", "2")], detached=True), "v.raw": GOOD_RAW})
case("nhdr-lineskip-garbage", "a number of lines", NHDR_ARGS,
     {"v.nhdr": nrrd([("data file", "v.raw"), ("line skip", "x")], detached=True), "v.raw": GOOD_RAW})
case("nrrd-gzip-corrupt", "inflate", NRRD_ARGS, {"v.nrrd": nrrd([("encoding", "gzip")], b"\x1f\x8b" + GOOD_RAW)})
case("nrrd-gzip-short", "inflate", NRRD_ARGS, {"v.nrrd": nrrd([("encoding", "gzip")], gzip.compress(GOOD_RAW[:30]))})
case("nrrd-gzip-long", "inflate", NRRD_ARGS, {"v.nrrd": nrrd([("encoding", "gzip")], gzip.compress(GOOD_RAW * 2))})
case("nrrd-gzip-truncated", "inflate", NRRD_ARGS, {"v.nrrd": nrrd([("encoding", "gzip")], gzip.compress(GOOD_RAW)[:15])})
case("nrrd-gzip-from-end", "cannot be read from its end", NHDR_ARGS,
     {"v.nhdr": nrrd([("encoding", "gzip"), ("data file", "v.raw"), ("byte skip", "-1")], detached=True),
      "v.raw": gzip.compress(GOOD_RAW)})
case("nrrd-nan-voxel", "NaN or infinite voxel", NRRD_ARGS,
     {"v.nrrd": nrrd([("type", "float"), ("sizes", "2 2 2"), ("endian", "little")], struct.pack("<8f", 0, 1, 2, 3, 4, float("nan"), 6, 7))})

# ---- environment maps ---------------------------------------------------------------------------
ENV_ARGS = ["--input", "phantom:sphere", "--iso", "500", "--env"]
HDR = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n"


def exr(channels, width, height, value=lambda c, x, y: 1.0):
    """An uncompressed scanline OpenEXR file of FLOAT channels (the names, sorted as the format
    requires), each pixel value(channel, x, y)."""
    channels = sorted(channels)

    def attribute(name, kind, value):
        return name.encode() + b"\0" + kind.encode() + b"\0" + struct.pack("<i", len(value)) + value

    chlist = b"".join(c.encode() + b"\0" + struct.pack("<iB3xii", 2, 0, 1, 1) for c in channels) + b"\0"
    box = struct.pack("<4i", 0, 0, width - 1, height - 1)
    header = (b"\x76\x2f\x31\x01" + struct.pack("<i", 2) + attribute("channels", "chlist", chlist)
              + attribute("compression", "compression", b"\0") + attribute("dataWindow", "box2i", box)
              + attribute("displayWindow", "box2i", box) + attribute("lineOrder", "lineOrder", b"\0")
              + attribute("pixelAspectRatio", "float", struct.pack("<f", 1))
              + attribute("screenWindowCenter", "v2f", struct.pack("<2f", 0, 0))
              + attribute("screenWindowWidth", "float", struct.pack("<f", 1)) + b"\0")
    lines = [b"".join(struct.pack("<%df" % width, *[value(c, x, y) for x in range(width)]) for c in channels)
             for y in range(height)]
    blocks, offset = [], len(header) + 8 * height
    for y, data in enumerate(lines):
        blocks.append(struct.pack("<ii", y, len(data)) + data)
    offsets = []
    for block in blocks:
        offsets.append(offset)
        offset += len(block)
    return header + struct.pack("<%dQ" % height, *offsets) + b"".join(blocks)


case("hdr-zero-size", "not a 2D image", ENV_ARGS + ["e.hdr"], {"e.hdr": HDR + b"-Y 0 +X 0\n"})
# A finite texel whose square overflows float (RGBE exponent 200: about 1.8e19).
case("hdr-too-bright", "brightest radiance is", ENV_ARGS + ["e.hdr"],
     {"e.hdr": HDR + b"-Y 2 +X 4\n" + bytes([128, 128, 128, 128]) * 7 + bytes([255, 255, 255, 200])})
case("hdr-negative-size", "size -5 is negative", ENV_ARGS + ["e.hdr"], {"e.hdr": HDR + b"-Y -5 +X 8\n"})
case("hdr-size-overflow", "not a whole number below 2", ENV_ARGS + ["e.hdr"], {"e.hdr": HDR + b"-Y 4294967304 +X 8\n"})
case("hdr-size-not-a-number", "not a whole number", ENV_ARGS + ["e.hdr"], {"e.hdr": HDR + b"-Y 8 +X 0x10\n"})
case("hdr-huge", "memory limit", ENV_ARGS + ["e.hdr"], {"e.hdr": HDR + b"-Y 100000 +X 100000\n" + bytes(4000)})
case("hdr-no-size-line", "ends before its resolution line", ENV_ARGS + ["e.hdr"], {"e.hdr": HDR})
case("hdr-truncated", "pixels end at scanline 0 of 64", ENV_ARGS + ["e.hdr"], {"e.hdr": HDR + b"-Y 64 +X 64\n" + bytes(100)})
case("hdr-truncated-run-length", "pixels end in scanline 1", ENV_ARGS + ["e.hdr"],
     {"e.hdr": HDR + b"-Y 2 +X 8\n" + (b"\x02\x02\x00\x08" + b"\x88\x80" * 4) + b"\x02\x02\x00\x08\x88\x80"})
case("hdr-run-past-the-line", "run of 9 pixels at x = 0 of 8", ENV_ARGS + ["e.hdr"],
     {"e.hdr": HDR + b"-Y 1 +X 8\n\x02\x02\x00\x08\x89\x80" + bytes(40)})
case("hdr-literal-past-the-line", "literal of 6 pixels at x = 4 of 8", ENV_ARGS + ["e.hdr"],
     {"e.hdr": HDR + b"-Y 1 +X 8\n\x02\x02\x00\x08\x84\x80\x06" + bytes(40)})
case("hdr-empty-literal", "literal of 0 pixels", ENV_ARGS + ["e.hdr"],
     {"e.hdr": HDR + b"-Y 1 +X 8\n\x02\x02\x00\x08\x00" + bytes(40)})
case("hdr-scanline-width", "claims a width of 9, the header 8", ENV_ARGS + ["e.hdr"],
     {"e.hdr": HDR + b"-Y 1 +X 8\n\x02\x02\x00\x09" + bytes(40)})
case("hdr-xyze", "format '32-bit_rle_xyze' is not supported", ENV_ARGS + ["e.hdr"],
     {"e.hdr": b"#?RADIANCE\nFORMAT=32-bit_rle_xyze\n\n-Y 1 +X 1\n\x80\x80\x80\x80"})
case("hdr-orientation", "not in the standard orientation", ENV_ARGS + ["e.hdr"],
     {"e.hdr": HDR + b"+X 1 -Y 1\n\x80\x80\x80\x80"})
case("hdr-endless-header-line", "line of the HDR header is longer than 4096", ENV_ARGS + ["e.hdr"],
     {"e.hdr": b"#?RADIANCE\n" + b"x" * 100000})
case("hdr-endless-header", "HDR header is longer than 65536", ENV_ARGS + ["e.hdr"],
     {"e.hdr": b"#?RADIANCE\n" + b"COMMENT=x\n" * 10000})
case("hdr-garbage", "not a Radiance HDR file", ENV_ARGS + ["e.hdr"], {"e.hdr": bytes(range(256)) * 4})
case("hdr-empty", "not a Radiance HDR file", ENV_ARGS + ["e.hdr"], {"e.hdr": b""})
case("exr-garbage", "not an OpenEXR file", ENV_ARGS + ["e.exr"], {"e.exr": bytes(range(256)) * 4})
case("exr-magic-then-garbage", "cannot read", ENV_ARGS + ["e.exr"], {"e.exr": b"\x76\x2f\x31\x01" + bytes(500)})
case("exr-layers-only", "no R, G and B channels, nor a Y or a single one \\(it has ao.Y, depth.Z\\)", ENV_ARGS + ["e.exr"],
     {"e.exr": exr(["ao.Y", "depth.Z"], 4, 2)})
case("exr-nan", "pixel \\(2, 1\\) is not finite", ENV_ARGS + ["e.exr"],
     {"e.exr": exr(["R", "G", "B"], 4, 2, lambda c, x, y: float("nan") if (c, x, y) == ("G", 2, 1) else 1.0)})
case("exr-truncated", "cannot read", ENV_ARGS + ["e.exr"], {"e.exr": exr(["R", "G", "B"], 16, 8)[:-200]})
case("env-unknown-extension", "unsupported environment format", ENV_ARGS + ["e.png"], {"e.png": b"x"})
case("env-missing", "cannot open environment file", ENV_ARGS + ["nope.hdr"])
case("env-cube-missing-faces", "has no face px", ENV_ARGS + ["cube"], {"cube/readme.txt": "faces go here"})
case("env-cube-bad-face", "not a 2D image", ENV_ARGS + ["cube"],
     {"cube/" + f + ".hdr": HDR + b"-Y 0 +X 0\n" for f in ("px", "nx", "py", "ny", "pz", "nz")})
for v in ["nan,1,1", "1,inf,1", "-1,1,1", "1,2", "1,1,1garbage", "1,,1", "", "1,1,1,1", "a,b,c", "1e999,1,1"]:
    case("env-color-" + (v.replace(",", "_") or "empty"), "three finite non-negative numbers", ENV_ARGS + ["color:" + v])

# ---- JSON scenes --------------------------------------------------------------------------------
SCENE = ["--scene", "s.json"]
for doc, expect in [
        ({"volume": {"phantom": "sphere", "dimensions": [4294967300, 8, 8]}}, "must be an integer in \\[2, 2048\\], got 4294967300"),
        ({"volume": {"phantom": "sphere", "dimensions": [1, 8, 8]}}, "got 1"),
        ({"volume": {"phantom": "sphere", "dimensions": [2049, 8, 8]}}, "got 2049"),
        ({"volume": {"phantom": "sphere", "dimensions": [8.5, 8, 8]}}, "got 8.5"),
        ({"volume": {"phantom": "sphere", "dimensions": ["8", 8, 8]}}, "got \"8\""),
        ({"volume": {"phantom": "sphere", "dimensions": [8, 8]}}, "array of 3 integers"),
        ({"volume": {"phantom": "sphere", "dimensions": [2048, 2048, 2048]}}, "memory limit"),
        ({"image": {"width": 18446744073709551615}}, "got 18446744073709551615"),
        ({"image": {"width": -1}}, "got -1"),
        ({"image": {"width": 0}}, "got 0"),
        ({"image": {"height": 16385}}, "got 16385"),
        ({"sampling": {"seed": -5}}, "got -5"),
        ({"sampling": {"bisection": 33}}, "got 33"),
        ({"passes": {"ao": {"rays": 1e9}}}, "must be an integer"),
        ({"isosurfaces": [{"value": 1}, {"value": 2}, {"value": 3}, {"value": 4}, {"value": 5}]}, "1 to 4 surfaces"),
        ({"isosurfaces": []}, "1 to 4 surfaces"),
        ({"isosurfaces": [{"kd": 0.5}]}, "value"),
        ({"isosurfaces": [{"value": 500, "kd": -1}]}, "kd"),
        ({"isosurfaces": [{"value": 500, "kd": [1e308, 0.5, 0.5]}]},
         "'isosurfaces\\[0\\].kd\\[0\\]': must be a number in \\[0, 1000\\], got 1e\\+308"),
        ({"environment": {"rotation": 1e308}},
         "'environment.rotation': must be in \\[-1e\\+06, 1e\\+06\\], got 1e\\+308"),
        ({"isosurfaces": [{"value": 500, "ior": 0}]}, "ior"),
        ({"environment": {"intensity": -1}}, "intensity"),
        ({"environment": {"intensity": 1e20}}, "brightest radiance is"),
        ({"environment": {"color": [1, 1]}}, "color"),
        ({"camera": {"view_angle": 0}}, "view_angle"),
        ({"camera": {"view_angle": 180}}, "view_angle"),
        ({"camera": {"view_up": [0, 0, 0]}}, "must not be zero"),
        ({"attenuation": {"tau": 0}}, "tau"),
        ({"attenuation": {"opacity": [[0, 2]]}}, "opacity"),
        ({"sampling": {"lobe_threshold": 1.5}}, "lobe_threshold"),
        ({"sampling": {"strategy": "best"}}, "'sampling.strategy': must be one of"),
        ({"sampling": {"strategy": 3}}, "'sampling.strategy': must be a string"),
        ({"sampling": {"sequence": "halton"}}, "'sampling.sequence': must be one of"),
        ({"sampling": {"adaptive": "yes"}}, "'sampling.adaptive': must be true or false"),
        ({"sampling": {"lobe_sampler": "ggx"}}, "sampling.lobe_sampler"),
        ({"sampling": {"environment_compensation": 1}}, "sampling.environment_compensation"),
        ({"sampling": {"firefly_clamp": -1}}, "sampling.firefly_clamp"),
        ({"sampling": {"estimator": "paper", "strategy": "mis"}}, "sampling.estimator 'paper'.*sampling.strategy 'paper', not 'mis'"),
        ({"camera": {"fov": 30}}, "unknown key"),
        ({"volume": {"path": "v.mhd", "phantom": "sphere"}}, "not both"),
        ({"volume": {"path": ""}}, "'volume.path': must not be empty"),
        ({"environment": {"path": ""}}, "'environment.path': must not be empty"),
        ({"environment": {"cube": ""}}, "'environment.cube': must not be empty")]:
    name = "json-" + hashlib.sha1(json.dumps(doc, sort_keys=True).encode()).hexdigest()[:8]
    case(name + "-" + list(doc)[0], expect, SCENE, {"s.json": json.dumps(doc)})
for text, label in [("{", "truncated"), ("", "empty"), ("[1,2,3]", "array"), ("{\"a\": 1e400}", "huge-number"),
                    ("\xff\xfe{}", "not-utf8"), ("{" * 100000 + "}" * 100000, "deep-nesting"), ("nan", "nan")]:
    case("json-" + label, "scene", SCENE, {"s.json": text.encode("latin-1")})
case("json-missing", "cannot open scene file", ["--scene", "nope.json"])

# ---- number flags -------------------------------------------------------------------------------
BASE = ["--input", "phantom:sphere", "--iso", "500"]
for flag, values, expect in [
        ("--time-budget", ["nan", "inf", "-1", "1e99", "abc", "1x", ""], "--time-budget"),
        ("--target-error", ["nan", "inf", "-0.1", "1e99x"], "--target-error"),
        ("--exposure", ["nan", "-1", "inf", "1e10"], "--exposure"),
        ("--spp", ["0", "-1", "99999999999", "x", "1.5"], "--spp"),
        ("--seed", ["-1", "2147483648", "x", "1e3"], "--seed"),
        ("--threads", ["-1", "5000", "x"], "--threads"),
        ("--size", ["0x64", "64x0", "16385x16", "18446744073709551615x16", "16x", "x16", "16x16x16", "1e3x16", "-16x16", "abc"], "--size"),
        ("--memory-limit", ["0", "-1", "abc", "1Q", "1e30", "nan"], "--memory-limit"),
        ("--iso", ["nan", "inf", "x"], "--iso"),
        ("--preset", ["fast", ""], "--preset"),
        ("--renderer", ["cuda"], "--renderer"),
        ("--estimator", ["biased"], "--estimator"),
        ("--strategy", ["best", ""], "--strategy"),
        ("--sequence", ["halton"], "--sequence"),
        ("--adaptive", ["yes", "1"], "--adaptive"),
        ("--lobe-sampler", ["ggx"], "--lobe-sampler"),
        ("--env-compensation", ["true"], "--env-compensation"),
        ("--firefly-clamp", ["nan", "inf", "-1", "1e99", "x"], "--firefly-clamp"),
        # An empty path (an unset shell variable) names no file, and is not the flag's absence.
        ("--input", [""], "--input: needs a path"),
        ("--env", [""], "--env: needs a path"),
        ("--scene", [""], "--scene: needs a path"),
        ("--png", [""], "--png: needs a path"),
        ("--report", [""], "--report: needs a path")]:
    for v in values:
        args = [a for a in BASE if flag != "--iso" or a not in ("--iso", "500")] + [flag, v]
        case("flag%s-%s" % (flag, v or "empty"), expect, args)
case("flag-unknown", "not expected", BASE + ["--bogus"])
case("flag-paper-estimator-with-mis", "sampling.estimator 'paper'.*not 'environment'",
     BASE + ["--estimator", "paper", "--strategy", "environment"])
case("flag--size-memory-bomb", "an image of 16384x16384 pixels would need", BASE + ["--size", "16384x16384"])
# Refused before a GPU window of that size opens (it took a minute of OpenGL out-of-memory errors
# and exited 1), with a display or without one.
case("flag--size-memory-bomb-gpu", "an image of 16384x16384 pixels would need",
     BASE + ["--renderer", "gpu", "--size", "16384x16384", "--memory-limit", "1G"])
case("flag--memory-limit-tiny", "more than the memory limit of 1.0 KB", BASE + ["--memory-limit", "1K"])
case("phantom-unknown", "unknown phantom 'teapot'", ["--input", "phantom:teapot"])
case("target-unbounded", "--target-error needs a bound", BASE + ["--target-error", "0.01"])

# ---- outputs ------------------------------------------------------------------------------------
GOOD = {"v.mhd": mhd(), "v.raw": GOOD_RAW}
case("out-over-volume-header", "it is the input 'v.mhd'", VOLUME_ARGS + ["--output", "v.mhd"], GOOD)
case("out-over-volume-raw", "it is the input", VOLUME_ARGS + ["--output", "v.raw"], GOOD)
case("out-over-volume-raw-other-name", "it is the input", VOLUME_ARGS + ["--output", "./v.raw"], GOOD)
case("out-over-scene", "it is the input 's.json'", SCENE + ["--output", "s.json"], {"s.json": "{}"})
case("out-png-over-scene", "it is the input 's.json'", SCENE + ["--png", "s.json"], {"s.json": "{}"})
case("out-report-over-scene", "it is the input", SCENE + ["--report", "s.json"], {"s.json": "{}"})
case("out-over-env", "it is the input", ENV_ARGS + ["e.hdr", "--output", "e.hdr"], {"e.hdr": HDR + b"-Y 0 +X 0\n"})
case("out-png-equals-exr", "two outputs are the same file", BASE + ["--output", "a.exr", "--png", "a.exr"])
case("out-report-equals-exr", "two outputs are the same file", BASE + ["--output", "x.exr", "--report", "x.exr"])
case("out-report-equals-png", "two outputs are the same file", BASE + ["--png", "x.png", "--report", "x.png"])
case("out-directory", "it is a directory", BASE + ["--output", "sub"], {"sub/keep": "x"})
case("out-png-directory", "it is a directory", BASE + ["--png", "sub"], {"sub/keep": "x"})
case("out-dev-full", "not a regular file", BASE + ["--output", "/dev/full"])
case("out-dev-null", "not a regular file", BASE + ["--report", "/dev/null"])
case("out-symlink", "not a regular file", BASE + ["--output", "link.exr"], {"target.exr": "keep", "@link.exr": "target.exr"})
case("out-read-only", "read-only", BASE + ["--output", "ro.exr"], {"ro.exr": "keep"}, {"ro.exr": 0o444})
case("out-png-read-only", "read-only", BASE + ["--png", "ro.png"], {"ro.png": "keep"}, {"ro.png": 0o444})
case("out-in-proc", "no file can be created", BASE + ["--report", "/proc/mcv-report.json"])
case("out-missing-folder", "does not exist or is not writable", BASE + ["--output", "no/such/out.exr"])
case("out-trailing-slash", "not a file name", BASE + ["--output", "out/"])
case("out-empty-name", "--output: needs a path", BASE + ["--output", ""])
case("out-png-failure-keeps-exr", "does not exist or is not writable", BASE + ["--output", "old.exr", "--png", "no/x.png"],
     {"old.exr": "old"})


def snapshot(root):
    state = {}
    for folder, dirs, files in os.walk(root):
        for f in files + dirs:
            path = os.path.join(folder, f)
            rel = os.path.relpath(path, root)
            if os.path.islink(path):
                state[rel] = "link:" + os.readlink(path)
            elif os.path.isfile(path):
                with open(path, "rb") as fh:
                    state[rel] = hashlib.sha1(fh.read()).hexdigest() + oct(os.stat(path).st_mode)
            else:
                state[rel] = "dir"
    return state


def run(name, expect, args, files, modes):
    work = tempfile.mkdtemp(prefix="mcv-hostile-")
    try:
        for rel, content in files.items():
            link = rel.startswith("@")
            path = os.path.join(work, rel.lstrip("@"))
            os.makedirs(os.path.dirname(path), exist_ok=True)
            if link:
                os.symlink(content, path)
                continue
            with open(path, "wb") as fh:
                fh.write(content.encode() if isinstance(content, str) else content)
        for rel, mode in modes.items():
            os.chmod(os.path.join(work, rel), mode)
        before = snapshot(work)
        devices = {p: os.stat(p).st_mode for p in ("/dev/full", "/dev/null")}
        try:
            done = subprocess.run([RENDERER, "--quiet", "--size", "16x16", "--renderer", "reference"] + args, cwd=work,
                                  capture_output=True, text=True, errors="replace", timeout=TIMEOUT)
        except subprocess.TimeoutExpired:
            return "hang (over %d s)" % TIMEOUT
        problems = []
        if done.returncode < 0 or done.returncode >= 128:
            problems.append("crashed (status %d)" % done.returncode)
        elif done.returncode != 2:
            problems.append("exit %d, not 2" % done.returncode)
        errors = [line for line in done.stderr.splitlines() if line.startswith("mcvolume-render: error: ")]
        if not errors:
            problems.append("no 'mcvolume-render: error:' line")
        elif not re.search(expect, errors[0]):
            problems.append("the message does not say '%s'" % expect)
        after = snapshot(work)
        if after != before:
            changed = sorted(set(after.items()) ^ set(before.items()))
            problems.append("files changed or left behind: %s" % ", ".join(sorted({c[0] for c in changed})))
        for p, mode in devices.items():
            if os.stat(p).st_mode != mode:
                problems.append("%s was replaced" % p)
        return "; ".join(problems) + ("" if not problems else "\n    " + (errors[0] if errors else done.stderr.strip()[-300:]))
    finally:
        for folder, dirs, fs in os.walk(work):
            for d in dirs:
                os.chmod(os.path.join(folder, d), 0o755)
        shutil.rmtree(work, ignore_errors=True)


def main():
    names = [c[0] for c in CASES]
    duplicates = {n for n in names if names.count(n) > 1}
    if duplicates:
        print("duplicate case names: %s" % ", ".join(sorted(duplicates)))
        return 1
    passed = failed = 0
    for name, expect, args, files, modes in CASES:
        if ONLY and ONLY not in name:
            continue
        problem = run(name, expect, args, files, modes)
        if problem:
            failed += 1
            print("FAIL %s: %s" % (name, problem))
        else:
            passed += 1
            print("ok   %s" % name)
    print("%d passed, %d failed" % (passed, failed))
    return 0 if failed == 0 and passed > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
