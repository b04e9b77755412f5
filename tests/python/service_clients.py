"""Foreign clients against a running `signcast serve`: grpcio (stubs generated here from
proto/signcast.proto with grpcio-tools) and the `websockets` package.

Usage: python3 service_clients.py --grpc HOST:PORT --http HOST:PORT --avatar NAME
Exits 0 when every check passes; prints one line per check and a closing count.
"""

import argparse
import asyncio
import json
import math
import pathlib
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]
PROTO_DIR = ROOT / "proto" / "proto"


def load_stubs(out_dir):
    from grpc_tools import protoc

    args = [
        "protoc",
        f"-I{PROTO_DIR}",
        f"--python_out={out_dir}",
        f"--grpc_python_out={out_dir}",
        str(PROTO_DIR / "signcast.proto"),
    ]
    if protoc.main(args) != 0:
        raise RuntimeError("grpc_tools.protoc failed on signcast.proto")
    sys.path.insert(0, str(out_dir))
    import signcast_pb2
    import signcast_pb2_grpc

    return signcast_pb2, signcast_pb2_grpc


def decode_rotation(packed):
    """smallest-three-16, as documented at the top of signcast.proto."""
    largest = (packed >> 48) & 3
    q = [0.0] * 4
    shift = 0
    total = 0.0
    for i in range(4):
        if i == largest:
            continue
        raw = (packed >> shift) & 0xFFFF
        v = (raw / 65534 * 2 - 1) / math.sqrt(2)
        q[i] = v
        total += v * v
        shift += 16
    q[largest] = math.sqrt(max(0.0, 1.0 - total))
    return q


def sigml(n):
    signs = "".join(
        f'<hns_sign gloss="sign{i}"><hamnosys_manual><hamflathand/><hamextfingeru/>'
        f"<hampalml/><hamshoulders/><hammoveo/></hamnosys_manual></hns_sign>"
        for i in range(n)
    )
    return f"<sigml>{signs}</sigml>"


class Checks:
    def __init__(self):
        self.passed = 0
        self.failed = 0

    def check(self, name, ok, detail=""):
        if ok:
            self.passed += 1
            print(f"ok   {name}")
        else:
            self.failed += 1
            print(f"FAIL {name} {detail}")


def grpc_checks(c, pb, pb_grpc, addr, avatar):
    import grpc

    channel = grpc.insecure_channel(addr)
    stub = pb_grpc.SigncastStub(channel)

    listed = stub.ListAvatars(pb.ListAvatarsRequest(), timeout=10)
    names = [a.name for a in listed.avatars]
    c.check("grpc ListAvatars lists the avatar", avatar in names, names)

    clip = stub.Animate(pb.AnimateRequest(avatar=avatar, sigml=sigml(2), fps=25), timeout=30)
    expected = max(1, math.ceil(clip.duration * 25 - 1e-3))
    c.check("grpc Animate frame count matches duration", len(clip.frames) == expected, (len(clip.frames), expected))
    c.check("grpc Animate first frame is a key frame with every bone",
            clip.frames[0].key and len(clip.frames[0].rotations) == len(clip.bones))
    later_ok = all(not f.key and len(f.rotations) == len(clip.moving_bones) for f in clip.frames[1:])
    c.check("grpc Animate later frames carry only moving bones", later_ok)
    norms = [sum(v * v for v in decode_rotation(r)) for f in clip.frames for r in f.rotations]
    c.check("rotations decode to unit quaternions", all(abs(n - 1) < 1e-5 for n in norms))
    c.check("grpc Animate has both signs", [s.gloss.lower() for s in clip.signs] == ["sign0", "sign1"])

    req = pb.StreamRequest(avatar=avatar, sigml=sigml(1),
                           options=pb.StreamOptions(mode=pb.MODE_BURST, fps=25))
    kinds = []
    frames = 0
    frame_count = None
    for ev in stub.Stream(req, timeout=30):
        kind = ev.WhichOneof("event")
        kinds.append(kind)
        if kind == "clip_start":
            frame_count = ev.clip_start.frame_count
        if kind == "frames":
            frames += len(ev.frames.frames)
    c.check("grpc Stream starts with header and clip_start", kinds[:2] == ["header", "clip_start"], kinds[:3])
    c.check("grpc Stream ends with end", kinds[-1] == "end", kinds[-1:])
    c.check("grpc Stream has sign marks", kinds.count("sign") == 2, kinds.count("sign"))
    c.check("grpc Stream sends every frame", frame_count and frames == frame_count, (frames, frame_count))

    try:
        stub.Animate(pb.AnimateRequest(avatar="nobody", sigml=sigml(1)), timeout=10)
        c.check("grpc unknown avatar is NOT_FOUND", False, "no error")
    except grpc.RpcError as e:
        c.check("grpc unknown avatar is NOT_FOUND", e.code() == grpc.StatusCode.NOT_FOUND, e.code())
    try:
        stub.Animate(pb.AnimateRequest(avatar=avatar, sigml="<sigml><hns_sign></sigml>"), timeout=10)
        c.check("grpc malformed XML is INVALID_ARGUMENT", False, "no error")
    except grpc.RpcError as e:
        c.check("grpc malformed XML is INVALID_ARGUMENT", e.code() == grpc.StatusCode.INVALID_ARGUMENT, e.code())
    channel.close()


async def websocket_checks(c, http_addr, avatar):
    import websockets

    url = f"ws://{http_addr}/v1/stream"
    async with websockets.connect(url, max_size=None) as ws:
        start = {"start": {"avatar": avatar, "sigml": sigml(1), "close_when_idle": True,
                           "options": {"mode": 0, "fps": 25}}}
        t0 = time.monotonic()
        await ws.send(json.dumps(start))
        kinds = []
        frame_times = []
        async for msg in ws:
            ev = json.loads(msg)
            kind = next(iter(ev))
            kinds.append(kind)
            if kind == "frames":
                frame_times.extend(time.monotonic() - t0 for _ in ev["frames"]["frames"])
        c.check("websocket JSON stream header first, end last", kinds[0] == "header" and kinds[-1] == "end",
                (kinds[:1], kinds[-1:]))
        span = frame_times[-1] - frame_times[0] if frame_times else 0
        expected = (len(frame_times) - 1) / 25
        c.check("websocket paced frames span their clip time", abs(span - expected) < 0.3, (span, expected))

    async with websockets.connect(url, subprotocols=["signcast.v1.proto"]) as ws:
        c.check("websocket server accepts the protobuf subprotocol", ws.subprotocol == "signcast.v1.proto",
                ws.subprotocol)

    async with websockets.connect(url) as ws:
        await ws.send("this is not json")
        ev = json.loads(await ws.recv())
        c.check("websocket bad first message gets a structured error",
                ev.get("error", {}).get("code") == "invalid_command", ev)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--grpc", required=True)
    ap.add_argument("--http", required=True)
    ap.add_argument("--avatar", default="anna")
    args = ap.parse_args()
    c = Checks()
    with tempfile.TemporaryDirectory() as tmp:
        pb, pb_grpc = load_stubs(tmp)
        grpc_checks(c, pb, pb_grpc, args.grpc, args.avatar)
    asyncio.run(websocket_checks(c, args.http, args.avatar))
    print(f"python clients: {c.passed} passed, {c.failed} failed")
    return 0 if c.failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
