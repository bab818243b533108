"""The defense's view of a field: the server shows the right-side team a field turned by 180 degrees.

rcssserver sends every player coordinates in which its own team defends the goal at
x = -52.5 (the right side's view is the left side's turned by 180 degrees: x -> -x,
y -> -y, directions + 180). librcsc and agent2d are written in that frame ("our goal",
``ServerParam::ourTeamGoalPos()``). So the defense's behaviours run unchanged on a
mirrored copy of the field, and the commands they choose carry back as they are: dash,
turn, kick and catch directions are relative to the player's own body.
"""

from __future__ import annotations


from hfo_sim.engine.geom import normalize_angle
from hfo_sim.engine.jit import kernel


@kernel
def _mirror_player(src, dst):
    dst.x = -src.x
    dst.y = -src.y
    dst.vx = -src.vx
    dst.vy = -src.vy
    dst.ax = -src.ax
    dst.ay = -src.ay
    dst.body = normalize_angle(src.body + 180.0)


@kernel
def mirror_into(f, m):
    """Copy field ``f`` into ``m`` (same shapes) turned by 180 degrees: the defense's frame."""
    for k in range(f.pl.shape[0]):
        m.pl[k] = f.pl[k]
        _mirror_player(f.pl[k], m.pl[k])
    m.ball.x = -f.ball.x
    m.ball.y = -f.ball.y
    m.ball.vx = -f.ball.vx
    m.ball.vy = -f.ball.vy
    m.ball.ax = -f.ball.ax
    m.ball.ay = -f.ball.ay
    m.game.time = f.game.time
    m.game.status = f.game.status
    m.game.noise = f.game.noise


@kernel
def copy_back(m, f, k):
    """Slot k's command and everything it keeps between cycles, from the mirrored ``m`` back into ``f``.

    The whole record is copied except the geometry (position, velocity, acceleration,
    body direction), which stays ``f``'s own.
    """
    p = f.pl[k]
    x, y, vx, vy, ax, ay, body = p.x, p.y, p.vx, p.vy, p.ax, p.ay, p.body
    f.pl[k] = m.pl[k]
    p = f.pl[k]
    p.x, p.y, p.vx, p.vy, p.ax, p.ay, p.body = x, y, vx, vy, ax, ay, body
