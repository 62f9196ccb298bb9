duration_s: 5
rate_hz: fast
