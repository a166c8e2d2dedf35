"""The arms of the studies beyond the paper (experiments/studies.py runs them), without
the model, so that the workflow plans them without importing numba.

Arm          one way to live the learning tests: reinforcers (REINFORCERS), the
             childhood selector's signal (constants.SIGNALS), the number of experts
             (EXPERT_COUNTS) and an unlearnable reinforcer (UNLEARNABLE, replacing
             UNLEARNABLE_EXPERT's)
STUDIES      study -> its arms' names; an arm in two studies (e.g. handmade_td) runs once
ARMS         name -> arm
arm_about    what an arm's log says of it (its /beyond/arm message, its metadata)
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

from tdcbim.constants import SIGNALS

REINFORCERS = ("handmade", "evolved", "random")
UNLEARNABLE = ("noise", "zero")
UNLEARNABLE_EXPERT = 2  # the expert whose reinforcer is replaced: blue's (hand-made row 3)
EXPERT_COUNTS = (3, 6, 12)


@dataclass(frozen=True)
class Arm:
    reinforcers: str  # one of REINFORCERS
    signal: str = "td"  # the childhood selector's reward, one of constants.SIGNALS
    experts: int = 3
    unlearnable: str = "none"  # or one of UNLEARNABLE (hand-made reinforcers only)

    @property
    def name(self) -> str:
        head = self.reinforcers if self.unlearnable == "none" else self.unlearnable
        return f"{head}_{self.signal}" + (f"_{self.experts}" if self.experts != 3 else "")

    @property
    def unlearnable_expert(self) -> int:
        return -1 if self.unlearnable == "none" else UNLEARNABLE_EXPERT

    def colours(self) -> list[int]:
        """The colour each expert's reinforcer rewards (1 red, 2 green, 3 blue), -1 where none."""
        if self.reinforcers != "handmade":
            return [-1] * self.experts
        return [-1 if e == self.unlearnable_expert else 1 + e % 3 for e in range(self.experts)]


_ABLATION = [Arm(r, s) for r in ("handmade", "evolved") for s in SIGNALS]
_UNLEARNABLE = [Arm("handmade", s, unlearnable=k) for k in UNLEARNABLE for s in SIGNALS]
_EXPERTS = [Arm(r, "td", n) for r in ("handmade", "random") for n in EXPERT_COUNTS]
# study -> its arms' names; an arm in two studies (e.g. handmade_td) runs once
STUDIES = {
    "ablation": [a.name for a in _ABLATION],
    "unlearnable": [a.name for a in _UNLEARNABLE] + [a.name for a in _ABLATION if a.reinforcers == "handmade"],
    "experts": [a.name for a in _EXPERTS],
}
ARMS = {a.name: a for a in _ABLATION + _UNLEARNABLE + _EXPERTS}


def arm_about(arm: Arm) -> dict:
    """What an arm's log says of it: its /beyond/arm message (and, less `arm` and
    `colours`, as text, its metadata)."""
    return asdict(arm) | {"arm": arm.name, "unlearnable_expert": arm.unlearnable_expert, "colours": arm.colours()}


def arm_metadata(arm: Arm) -> dict[str, str]:
    return {k: str(v) for k, v in arm_about(arm).items() if k not in ("arm", "colours")}
