# sources: the WOMD fixture's windows for the lane-index tests (skipped when ../shared is absent).
itraj_add_test(codes DEPS interacttraj::codes interacttraj::sources)
