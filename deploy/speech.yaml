# pbi-speech (services/speech, logic in common/speech). Paths are relative to this file.
grammar: speech/commands.gram        # JSGF; <command> is decoded, the other public rules name the parse
extra_dictionary: speech/extra.dict  # words cmudict lacks ("cye")
top_rule: command
# Acoustic model, dictionary, phonetic LM of the phone loop (Debian pocketsphinx-en-us):
model: /usr/share/pocketsphinx/model/en-us/en-us
dictionary: /usr/share/pocketsphinx/model/en-us/cmudict-en-us.dict
phone_lm: /usr/share/pocketsphinx/model/en-us/en-us-phone.lm.bin
phone_beam: 1.0e-20
topn: 8                    # Gaussians scored per mixture, both decoders (PocketSphinx's 4 loses words in noise)
# Utterance confidence = logistic(z), accepted at >= threshold, with
#   z = (d - offset) / scale + weight_min_word * min_word + weight_word_mean * word_mean
#       + weight_filler * filler_excess + weight_phones * (phone_ratio - 1)
# d: grammar - phone loop score, nat/frame; min_word / word_mean: the lowest / mean word
# score (word acoustic score - phone loop's over its frames, nat/frame); filler_excess: the
# share of frames the grammar explains as silence or noise beyond the phone loop's;
# phone_ratio: phones of the grammar words / speech phones of the phone loop. Fitted by
# pbi-bench-speech (common/speech/include/speech/recognizer.hpp, tests/bench/speech/README.md).
confidence:
  offset: -1.6946
  scale: 0.8086
  weight_min_word: 0.6308
  weight_word_mean: 0.3283
  weight_filler: -5.5972
  weight_phones: -0.9099
  threshold: 0.42
  # Per-word confidence (SpeechEvent words): logistic((word score - word_offset) / word_scale)
  word_offset: -3.5
  word_scale: 0.5
# Keyword spotting for one phrase beside the grammar (recognizer.hpp), heard at a log10
# score >= threshold whatever the grammar made of the audio: off. Measured for "stop", no
# threshold bought a stop without many false ones (tests/bench/speech/README.md).
keyphrase:
  phrase: ""
  threshold: 0
resample: true             # other rates than 16 kHz (8-192 kHz): resample, or refuse naming the rate
raw_rate: 16000            # Hz, of raw input (file or stdin; --rate overrides)
vad:
  threshold_db: 12         # above the noise floor: starts an utterance
  release_db: 9            # above the noise floor: keeps it going (hysteresis; at most threshold_db)
  min_speech_db: 30
  floor_window_s: 3        # a noise that has not let up for this long is the new floor (a vacuum switched on)
  onset_s: 0.05
  hangover_s: 0.25         # silence that ends an utterance; the event follows it
  early_hangover_s: 0.1    # ... when the partial hypothesis is a command no word could continue (0: off)
  early_min_words: 2       # ... of at least this many words ("accept" may be the start of "execute ...")
  early_parses: [stop]     # ... or of these parses (grammar rules), whatever their length
  preroll_s: 0.2
  max_utterance_s: 10
  partial_interval_s: 0.3
input: topic               # a WAV/raw file, "-" (stdin), "topic" (pbi/audio) or "pulse[:DEVICE]" (microphone)
format: auto
realtime: false
log_level: info
