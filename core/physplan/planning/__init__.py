"""Task planning through the selected planner: every plan, their count, the planning graph, and the reference
semantics of "all plans" (trace classes) that planners are checked against."""
