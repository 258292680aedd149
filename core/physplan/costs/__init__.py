"""Costs: played-out plans priced and ranked by the selected cost model, its verdict checked."""
