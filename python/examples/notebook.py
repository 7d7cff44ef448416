"""The README's "From Python" example, as a notebook would run it (cell by cell), from the
project root: `make python-example` (needs matplotlib; `make db` builds data/design.parquet)."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import pandas as pd

import aerostat

# %% The ascent of the Table 1 balloon, as a DataFrame
r = aerostat.ascent(diameter_m=5, wind_speed_m_per_s=3)  # Table 1, hatasim, continuous
print(round(r.summary["max_altitude_m"], 3), round(r.summary["max_length_m"], 2))
path = r.to_pandas()
print(path[["tether_length_m", "altitude_m", "drift_m", "tension_top_n"]].tail(3).to_string(index=False))

# %% Three balloons in one figure
fig, ax = plt.subplots(figsize=(6, 4))
for d in (4, 5, 6):
    p = aerostat.ascent(diameter_m=d).path  # columns as numpy arrays
    ax.plot(p["tether_length_m"], p["altitude_m"], label=f"D = {d} m")
ax.set_xlabel("released tether length L [m]"); ax.set_ylabel("altitude H [m]"); ax.legend()
fig.savefig("docs/python-ascent.png", dpi=100)

# %% Inverse design: which balloon and tether give X = H = 4000 m?
db = aerostat.open("data/design.parquet")
q = db.query(drift_m=4000, altitude_m=4000)
best = q.records()[0]
print(q.summary["status"], round(best["diameter_m"], 4), round(best["tether_length_m"], 2))

# %% A batch from a DataFrame: the caller's columns come back beside the answers
targets = pd.DataFrame({"site": ["ridge", "valley", "coast"],
                        "drift_m": [4000, 2000, 3000], "altitude_m": [4000, 1500, 2500]})
answers = db.batch(targets, keep=["site"]).to_pandas()  # your site column kept, your row order
print(answers[["site", "status", "diameter_m", "tether_length_m", "distance_m"]].to_string(index=False))
