# proto: pending
