# config: pending
