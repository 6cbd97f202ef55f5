"""Chapter 2, the human side: mocap, EMG, lumbar moment, EMG gains and the user's strategy."""
