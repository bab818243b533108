"""Regenerate tests/engine/kicking_reference.json from librcsc itself (not a test; run by hand).

What it does:

1. builds a small C++ harness against librcsc as HFO pins it (the static libraries of
   /work/hfo_real/librcsc/build): a PlayerAgent run in librcsc's *offline* mode, which
   reads server messages from a file; every ``(think)`` runs one task (a KickTable
   simulation or one Body_* action) and prints the result with 17 digits;
2. gets the server's init messages (server_param, player_param, player_type) by starting
   the real rcssserver (/work/hfo_real/rcssserver/build/bin/rcssserver) once with
   rcssserver's defaults and once with HFO's ``--deterministic`` settings (player_rand,
   ball_rand, kick_rand, wind_rand 0);
3. writes random scenes as fullstate messages (exact doubles), runs the harness, and
   stores scenes, tasks and librcsc's answers, plus the order of librcsc's 72 kick
   tables (KickTable::write) as a hash and calc_max_velocity samples.

Usage: ``python tests/engine/make_kicking_reference.py [seed]`` (needs g++, zlib, the
built librcsc and rcssserver; about a minute).
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import socket
import subprocess
import sys
import tempfile
import time

import numpy as np

LIBRCSC = "/work/hfo_real/librcsc"
RCSSSERVER = "/work/hfo_real/rcssserver/build/bin/rcssserver"
OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "kicking_reference.json")
KINDS = ("kt", "kt2", "smart", "smart2", "onestep", "stop", "hold", "clear")

HARNESS = r'''
#include <rcsc/player/player_agent.h>
#include <rcsc/player/player_command.h>
#include <rcsc/common/basic_client.h>
#include <rcsc/common/server_param.h>
#include <rcsc/action/kick_table.h>
#include <rcsc/action/body_smart_kick.h>
#include <rcsc/action/body_kick_one_step.h>
#include <rcsc/action/body_stop_ball.h>
#include <rcsc/action/body_hold_ball2008.h>
#include <rcsc/action/body_clear_ball2009.h>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
using namespace rcsc;

class RefAgent : public PlayerAgent {
    std::ifstream M_tasks;
public:
    RefAgent() { M_tasks.open(std::getenv("REF_TASKS")); }
protected:
    void handleServerParam() {
        KickTable::instance().createTables();
        if (std::getenv("REF_TABLE")) KickTable::instance().write(std::getenv("REF_TABLE"));
    }
    void printCommand() {
        const PlayerBodyCommand * c = effector().bodyCommand();
        if (!c) { std::printf(" none 0 0\n"); return; }
        if (const PlayerKickCommand * k = dynamic_cast<const PlayerKickCommand*>(c))
            std::printf(" kick %.17g %.17g\n", k->kickPower(), k->kickDir());
        else if (const PlayerTurnCommand * t = dynamic_cast<const PlayerTurnCommand*>(c))
            std::printf(" turn %.17g 0\n", t->turnMoment());
        else std::printf(" other 0 0\n");
    }
    void actionImpl() {
        std::string line;
        if (!std::getline(M_tasks, line)) return;
        std::istringstream in(line);
        std::string name; in >> name;
        const WorldModel & wm = world();
        std::printf("@@ ");
        if (name == "kt" || name == "kt2") {
            double tx, ty, fs, thr; int ms; in >> tx >> ty >> fs >> thr >> ms;
            KickTable::Sequence seq;
            bool ok = KickTable::instance().simulate(wm, Vector2D(tx, ty), fs, thr, ms, seq);
            if (name == "kt2") {
                double fs2, thr2; int ms2; in >> fs2 >> thr2 >> ms2;
                KickTable::Sequence seq2;
                ok = KickTable::instance().simulate(wm, Vector2D(tx, ty), fs2, thr2, ms2, seq2);
                seq = seq2;
            }
            std::printf("%d %.17g %.17g %d %d %.17g", (int)ok, seq.speed_, seq.power_,
                        (int)seq.pos_list_.size(), seq.flag_, seq.score_);
            for (size_t i = 0; i < seq.pos_list_.size(); ++i)
                std::printf(" %.17g %.17g", seq.pos_list_[i].x, seq.pos_list_[i].y);
            std::printf("\n");
            return;
        }
        bool r = false;
        if (name == "smart") {
            double tx, ty, fs, thr; int ms; in >> tx >> ty >> fs >> thr >> ms;
            r = Body_SmartKick(Vector2D(tx, ty), fs, thr, ms).execute(this);
        } else if (name == "smart2") {
            double tx, ty, fs, thr, fs2, thr2; int ms, ms2; in >> tx >> ty >> fs >> thr >> ms >> fs2 >> thr2 >> ms2;
            bool r1 = Body_SmartKick(Vector2D(tx, ty), fs, thr, ms).execute(this);
            r = Body_SmartKick(Vector2D(tx, ty), fs2, thr2, ms2).execute(this);
            std::printf("%d ", (int)r1);
        } else if (name == "onestep") {
            double tx, ty, fs; int force; in >> tx >> ty >> fs >> force;
            r = Body_KickOneStep(Vector2D(tx, ty), fs, force != 0).execute(this);
        } else if (name == "stop") {
            r = Body_StopBall().execute(this);
        } else if (name == "hold") {
            int do_turn, valid; double ttx, tty, ktx, kty; in >> do_turn >> ttx >> tty >> valid >> ktx >> kty;
            r = Body_HoldBall2008(do_turn != 0, Vector2D(ttx, tty),
                                  valid ? Vector2D(ktx, kty) : Vector2D::INVALIDATED).execute(this);
        } else if (name == "clear") {
            r = Body_ClearBall2009().execute(this);
        }
        std::printf("%d", (int)r);
        printCommand();
    }
};

int main(int argc, char ** argv) {
    double a, k, vx, vy;
    if (argc > 1 && std::string(argv[1]) == "cmv") {
        ServerParam::instance().parse("(server_param (ball_speed_max 3)(ball_accel_max 2.7)(max_power 100))", 8.0);
        while (std::scanf("%lf %lf %lf %lf", &a, &k, &vx, &vy) == 4) {
            Vector2D v = KickTable::calc_max_velocity(AngleDeg(a), k, Vector2D(vx, vy));
            std::printf("%.17g %.17g\n", v.x, v.y);
        }
        return 0;
    }
    RefAgent agent;
    BasicClient client;
    if (!agent.init(&client, argc, argv)) return 1;
    client.run(&agent);
    return 0;
}
'''


def build(work):
    src = os.path.join(work, "ref_agent.cpp")
    exe = os.path.join(work, "ref_agent")
    with open(src, "w") as fo:
        fo.write(HARNESS)
    libs = [os.path.join(LIBRCSC, "build", "lib", "librcsc_%s.a" % n)
            for n in ("agent", "param", "geom", "time", "net", "gz", "rcg", "ann")]
    subprocess.run(["g++", "-O2", "-w", "-I" + LIBRCSC, "-I" + os.path.join(LIBRCSC, "build"), src, "-o", exe]
                   + libs + ["-lz"], check=True)
    return exe


def server_messages(extra, port):
    """The init messages rcssserver sends a version-14 player (server_param, player_param, player_type)."""
    srv = subprocess.Popen([RCSSSERVER, "server::port=%d" % port, "server::coach_port=%d" % (port + 1),
                            "server::olcoach_port=%d" % (port + 2), "server::game_logging=0",
                            "server::text_logging=0", "server::synch_mode=1", "server::fullstate_l=1",
                            "server::fullstate_r=1"] + extra,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=tempfile.gettempdir())
    msgs = []
    try:
        time.sleep(1.5)
        s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        s.settimeout(2.0)
        s.sendto(b"(init REF (version 14))\0", ("127.0.0.1", port))
        while len(msgs) < 25:
            try:
                d, _ = s.recvfrom(65536)
            except socket.timeout:
                break
            msgs.append(d.rstrip(b"\0").decode())
    finally:
        srv.kill()
        srv.wait()
    return [m for m in msgs if m.startswith(("(server_param", "(player_param", "(player_type"))]


def g(v):
    return "%.17g" % v


def make_scene(rng, n_opp):
    """Self (slot 0, unum 7) with the ball kickable, a teammate (unum 8), n_opp opponents (the first their goalie)."""
    near_goal = rng.random() < 0.3
    sx = rng.uniform(30.0, 50.0) if near_goal else rng.uniform(-45.0, 50.0)
    sy = rng.uniform(-15.0, 15.0) if near_goal else rng.uniform(-32.0, 32.0)
    if rng.random() < 0.05:
        sx, sy = rng.uniform(-3, 3), rng.uniform(-3, 3)     # near the centre (checkCollisionAfterRelease)
    spd = rng.choice([0.0, rng.uniform(0.0, 0.3), rng.uniform(0.0, 1.0)])
    sa = rng.uniform(-math.pi, math.pi)
    d = rng.uniform(0.4, 1.02)
    a = rng.uniform(-math.pi, math.pi)
    bx, by = sx + d * math.cos(a), sy + d * math.sin(a)
    bs = rng.choice([0.0, rng.uniform(0.0, 0.5), rng.uniform(0.0, 2.0)])
    ba = rng.uniform(-math.pi, math.pi)
    players = [[sx, sy, spd * math.cos(sa), spd * math.sin(sa), rng.uniform(-180.0, 180.0)],
               [sx - 15.0, -sy * 0.5, 0.0, 0.0, 0.0]]
    for _ in range(n_opp):
        r = rng.choice([rng.uniform(0.5, 2.5), rng.uniform(1.0, 5.0), rng.uniform(2.0, 12.0)])
        t = rng.uniform(-math.pi, math.pi)
        os_ = rng.choice([0.0, rng.uniform(0.0, 1.0)])
        oa = rng.uniform(-math.pi, math.pi)
        players.append([bx + r * math.cos(t), by + r * math.sin(t), os_ * math.cos(oa), os_ * math.sin(oa),
                        rng.uniform(-180.0, 180.0)])
    return {"players": players, "ball": [bx, by, bs * math.cos(ba), bs * math.sin(ba)]}


def make_task(rng, sc, kind):
    sx, sy = sc["players"][0][:2]

    def target():
        r = rng.uniform(3.0, 40.0)
        t = math.radians(rng.uniform(-180.0, 180.0))
        return sx + r * math.cos(t), sy + r * math.sin(t)

    if kind in ("kt", "kt2", "smart", "smart2"):
        tx, ty = target()
        fs = rng.choice([rng.uniform(0.3, 3.0), 3.0, rng.uniform(2.0, 3.2)])
        thr = fs * rng.choice([rng.uniform(0.5, 1.0), 0.99, 0.05])
        task = [kind, tx, ty, fs, thr, int(rng.choice([1, 2, 3]))]
        if kind in ("kt2", "smart2"):
            fs2 = rng.uniform(0.3, 3.0)
            task += [fs2, fs2 * 0.9, int(rng.choice([1, 2, 3]))]
        return task
    if kind == "onestep":
        tx, ty = target()
        return [kind, tx, ty, rng.uniform(0.3, 3.2), int(rng.random() < 0.3)]
    if kind == "hold":
        return [kind, int(rng.random() < 0.5), rng.uniform(-50, 50), rng.uniform(-30, 30), int(rng.random() < 0.5),
                sx + rng.uniform(-30, 30), sy + rng.uniform(-30, 30)]
    return [kind]


def fullstate(T, sc):
    parts = ["(fullstate %d (pmode play_on) (vmode high normal) (count 0 0 0 0 0 0 0 0) "
             "(arm (movable 0) (expires 0) (target 0 0) (count 0)) (score 0 0)" % T,
             " ((b) %s %s %s %s)" % tuple(g(v) for v in sc["ball"])]
    for i, p in enumerate(sc["players"]):
        head = "l 7 0" if i == 0 else "l 8 0" if i == 1 else "r 1 g 0" if i == 2 else "r %d 0" % (i - 1)
        parts.append(" ((p %s) %s %s %s %s %s 0 (8000 1 1 130600))" % ((head,) + tuple(g(v) for v in p)))
    return "".join(parts) + ")"


def run(exe, work, params, scenes, tasks, table_path=None):
    """One offline agent over the scenes (one cycle each); returns librcsc's answer lines."""
    log = ["(init l 7 play_on)"] + params + ["(hear 0 referee play_on)"]
    for T, sc in enumerate(scenes, start=1):
        log += [fullstate(T, sc), "(think)"]
    with open(os.path.join(work, "REF-1.ocl"), "w") as fo:
        fo.write("\n".join(log) + "\n")
    with open(os.path.join(work, "tasks.txt"), "w") as fo:
        for t in tasks:
            fo.write(" ".join(g(v) if isinstance(v, float) else str(v) for v in t) + "\n")
    env = dict(os.environ, REF_TASKS=os.path.join(work, "tasks.txt"))
    if table_path:
        env["REF_TABLE"] = table_path
    out = subprocess.run([exe, "--team_name", "REF", "--offline_client_number", "1", "--log_dir", work,
                          "--offline_log_ext", ".ocl"], capture_output=True, text=True, env=env, cwd=work)
    res = [l[3:] for l in out.stdout.split("\n") if l.startswith("@@ ")]
    if len(res) != len(tasks):
        raise SystemExit("librcsc answered %d of %d tasks (rc %d)" % (len(res), len(tasks), out.returncode))
    return res


def parse(kind, line):
    f = line.split()
    if kind in ("kt", "kt2"):
        n = int(f[3])
        return {"ok": int(f[0]), "speed": float(f[1]), "power": float(f[2]), "n": n, "flag": int(f[4]),
                "score": float(f[5]), "pos": [float(v) for v in f[6:6 + 2 * n]]}
    if kind == "smart2":
        return {"ret1": int(f[0]), "ret": int(f[1]), "cmd": f[2], "a": float(f[3]), "b": float(f[4])}
    return {"ret": int(f[0]), "cmd": f[1], "a": float(f[2]), "b": float(f[3])}


def main():
    seed = int(sys.argv[1]) if len(sys.argv) > 1 else 2024
    rng = np.random.default_rng(seed)
    work = tempfile.mkdtemp(prefix="kicking_ref_")
    exe = build(work)
    params = {1: server_messages([], 16123),
              0: server_messages(["server::player_rand=0", "server::ball_rand=0", "server::kick_rand=0",
                                  "server::wind_rand=0"], 16133)}
    cases = []
    table_path = os.path.join(work, "table.txt")
    for noise in (1, 0):
        for n_opp in (0, 1, 2, 4):
            scenes, tasks = [], []
            for kind in KINDS:
                for _ in range(3):
                    sc = make_scene(rng, n_opp)
                    scenes.append(sc)
                    tasks.append(make_task(rng, sc, kind))
            if n_opp == 1:
                # ball at rest in front, full speed ahead: the three-step kicks
                for _ in range(4):
                    sc = make_scene(rng, n_opp)
                    p = sc["players"][0]
                    p[2] = p[3] = 0.0
                    ang = math.radians(p[4] + rng.uniform(-40.0, 40.0))
                    sc["ball"] = [p[0] + 0.6 * math.cos(ang), p[1] + 0.6 * math.sin(ang), 0.0, 0.0]
                    t = math.radians(p[4] + rng.uniform(-10.0, 10.0))
                    scenes.append(sc)
                    tasks.append(["kt", p[0] + 30.0 * math.cos(t), p[1] + 30.0 * math.sin(t), 3.0, 2.97, 3])
            answers = run(exe, work, params[noise], scenes, tasks, table_path)
            for sc, task, ans in zip(scenes, tasks, answers):
                cases.append({"noise": noise, "n_opp": n_opp, "scene": sc, "task": task, "ref": parse(task[0], ans)})
    # the kick tables' order (origin, dest per path), as KickTable::write gives it
    lines = open(table_path).read().split("\n")
    i = 2 + int(lines[1])
    pairs = []
    for _ in range(72):
        n = int(lines[i])
        i += 1
        for row in lines[i:i + n]:
            o, d = row.split()[:2]
            pairs.append("%s,%s" % (o, d))
        i += n
    table_hash = hashlib.sha256(" ".join(pairs).encode()).hexdigest()
    # calc_max_velocity samples
    samples = []
    for _ in range(60):
        s = rng.choice([0.0, rng.uniform(0, 0.5), rng.uniform(0, 3.0)])
        th = rng.uniform(-math.pi, math.pi)
        samples.append([rng.uniform(-180, 180), rng.uniform(0.005, 0.027), s * math.cos(th), s * math.sin(th)])
    out = subprocess.run([exe, "cmv"], input="\n".join(" ".join(g(v) for v in r) for r in samples),
                         capture_output=True, text=True, check=True).stdout.split("\n")
    cmv = [r + [float(v) for v in l.split()] for r, l in zip(samples, out)]
    with open(OUT, "w") as fo:
        json.dump({"source": "librcsc (mhauskn/librcsc as HFO pins it), rcssserver init messages; "
                             "tests/engine/make_kicking_reference.py seed %d" % seed,
                   "table_order_sha256": table_hash, "calc_max_velocity": cmv, "cases": cases}, fo)
    print("wrote %d cases to %s" % (len(cases), OUT))


if __name__ == "__main__":
    main()
