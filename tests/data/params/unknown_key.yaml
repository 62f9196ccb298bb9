rate_hz: 30
duration_s: 5
rate_hzz: 31
