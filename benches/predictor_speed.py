"""How fast the TD predictor learns, with the paper's mu and the fast-predictor preset.

For seeds 0-19 of collision avoidance (policy 3B, room, 1000 steps): the step at which
the 20-step running mean of P first reaches 90% of its level over the last 200 steps,
and the mean internal reinforcement R' over steps 1-200. Quoted in DEVIATIONS.md and
rrl.PRESETS. Run: python benches/predictor_speed.py
"""

from __future__ import annotations

import numpy as np

import rrl


def main() -> None:
    for preset in ("paper", "fast-predictor"):
        reach, early = [], []
        for seed in range(20):
            m = rrl.run("collision", seed=seed, steps=1000, preset=preset).metrics
            p = m["prediction"].rolling(20).mean().to_numpy()
            level = np.nanmedian(p[-200:])
            reach.append(int(np.argmax(p >= 0.9 * level)))
            early.append(float(m["r_internal"].iloc[1:201].mean()))
        print(
            f"{preset:15s} P at 90% of its level after a median {np.median(reach):.0f} steps; "
            f"mean R' over steps 1-200: {np.median(early):.2f} (median over seeds)"
        )


if __name__ == "__main__":
    main()
