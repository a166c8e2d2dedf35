"""Facts of the setup that every layer shares, each stated once: the camera's sizes, the
floor's colour codes, the number of adult sub-tasks, the colours the track is drawn in, the
flat baselines' names, the selector's childhood signals and its adult modes.

The lowest layer: it imports nothing from tdcbim, and everything may import it.
"""

# ---------------------------------------------------------------- camera (FACT: 2 x 6 RGB)
ROWS, COLS, CHANNELS = 2, 6, 3
N_PIXELS = ROWS * COLS * CHANNELS  # 36 camera inputs: 12 cells x (red, green, blue)
N_INPUTS = N_PIXELS + 1  # plus the bias input, x[N_PIXELS] = 1

# ---------------------------------------------------------------- floor colours
BLACK, RED, GREEN, BLUE = 0, 1, 2, 3  # colour index of a floor pixel
COLOUR_NAMES = ("black", "red", "green", "blue")
N_COLOURS = len(COLOUR_NAMES)  # the colour that dominates a view is one of these
TRACK_RGB = {RED: (0.9, 0.1, 0.1), GREEN: (0.1, 0.7, 0.1), BLUE: (0.1, 0.2, 0.9)}  # drawn track (0-1)
# the robot drawn by its selected expert (expert e: EXPERT_RGB[e % len]), none a track colour
EXPERT_RGB = ((1.0, 0.6, 0.0), (0.6, 0.2, 0.8), (0.0, 0.75, 0.8), (0.55, 0.35, 0.2), (0.9, 0.4, 0.7), (0.5, 0.5, 0.5))

# ---------------------------------------------------------------- adulthood (FACT: six sub-tasks)
N_TASKS = 6
TASK_IDS = tuple(range(1, N_TASKS + 1))  # sub-tasks as the paper numbers them, 1..6

# ---------------------------------------------------------------- flat baselines of other libraries
# learners outside the default workflow (`tdcbim baseline`, `snakemake baselines`), by the
# name their logs and tables give them: PPO from stable-baselines3 (src/tdcbim/baselines.py)
BASELINES = ("ppo",)

# ---------------------------------------------------------------- childhood signals
# the selector's childhood reward (life.childhood_signal): td is eq. 3, the others its
# ablations; the index is the code the kernel reads
SIGNALS = ("td", "abs_td", "reward", "random")

# what an expert's childhood reward is credited for (life.reinforcer_credit): its
# reinforcer's output for the view, or that output times the step's speed share; the
# index is the code the kernel reads
CREDITS = ("view", "distance", "evolved")

# ---------------------------------------------------------------- the adult selector
# how the adult selector picks and learns (learning.adult_selector): every step (eq. 2,
# the paper's), or an option held until the colour in view changes or the trial ends
# (RECON, beyond the paper); the index is the code the kernel reads
ADULT_SELECTORS = ("step", "option")
