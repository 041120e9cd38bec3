#include "render/movie.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/dict.h>
#include <libavutil/imgutils.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace granudrag::render {

namespace {

std::string av_reason(int err) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(err, buf, sizeof buf);
  return buf;
}

void check(int err, const std::string& what) {
  if (err < 0) throw std::runtime_error("movie: " + what + ": " + av_reason(err));
}

}  // namespace

struct MovieWriter::Impl {
  std::string path, tmp;
  int width = 0, height = 0;          // of the frames given
  int enc_width = 0, enc_height = 0;  // even: yuv420p halves both
  AVFormatContext* fmt = nullptr;
  AVCodecContext* enc = nullptr;
  AVStream* stream = nullptr;
  SwsContext* sws = nullptr;
  AVFrame* yuv = nullptr;
  AVPacket* pkt = nullptr;
  std::vector<std::uint8_t> padded;  // RGBA at the encoded size
  std::int64_t next_pts = 0;
  bool open_file = false, finished = false;

  ~Impl() {
    if (pkt) av_packet_free(&pkt);
    if (yuv) av_frame_free(&yuv);
    if (sws) sws_freeContext(sws);
    if (enc) avcodec_free_context(&enc);
    if (fmt) {
      if (open_file) avio_closep(&fmt->pb);
      avformat_free_context(fmt);
    }
    if (!finished && !tmp.empty()) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
    }
  }

  void drain(bool flushing) {
    for (;;) {
      const int r = avcodec_receive_packet(enc, pkt);
      if (r == AVERROR(EAGAIN) || (flushing && r == AVERROR_EOF)) return;
      check(r, "encoding a frame");
      if (pkt->duration <= 0) pkt->duration = 1;  // one frame: the last one keeps its time
      av_packet_rescale_ts(pkt, enc->time_base, stream->time_base);
      pkt->stream_index = stream->index;
      check(av_interleaved_write_frame(fmt, pkt), "writing " + tmp);
    }
  }
};

MovieWriter::MovieWriter(const std::string& path, int width, int height,
                         const MovieOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (width <= 0 || height <= 0) throw std::invalid_argument("movie: empty frame size");
  if (options.fps <= 0) throw std::invalid_argument("movie: fps must be positive");
  m.path = path;
  m.width = width;
  m.height = height;
  m.enc_width = width + (width & 1);
  m.enc_height = height + (height & 1);
  static std::atomic<unsigned long> counter{0};
  const std::filesystem::path target(path);
  if (target.has_parent_path()) std::filesystem::create_directories(target.parent_path());
  m.tmp = path + ".tmp." + std::to_string(long(::getpid())) + "." +
          std::to_string(counter.fetch_add(1)) + ".mp4";

  av_log_set_level(AV_LOG_ERROR);  // x264 reports its statistics at info level
  check(avformat_alloc_output_context2(&m.fmt, nullptr, "mp4", m.tmp.c_str()), "mp4 muxer");
  m.fmt->flags |= AVFMT_FLAG_BITEXACT;
  const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
  if (!codec)
    throw std::runtime_error("movie: libavcodec has no libx264 encoder (Debian's libavcodec has)");
  m.enc = avcodec_alloc_context3(codec);
  if (!m.enc) throw std::runtime_error("movie: cannot allocate the encoder");
  m.enc->width = m.enc_width;
  m.enc->height = m.enc_height;
  m.enc->pix_fmt = AV_PIX_FMT_YUV420P;
  m.enc->time_base = AVRational{1, options.fps};
  m.enc->framerate = AVRational{options.fps, 1};
  m.enc->gop_size = options.fps;
  m.enc->thread_count = 1;
  m.enc->flags |= AV_CODEC_FLAG_BITEXACT;
  if (m.fmt->oformat->flags & AVFMT_GLOBALHEADER) m.enc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  av_opt_set(m.enc->priv_data, "preset", "medium", 0);
  av_opt_set(m.enc->priv_data, "crf", std::to_string(options.crf).c_str(), 0);
  check(avcodec_open2(m.enc, codec, nullptr), "opening libx264");

  m.stream = avformat_new_stream(m.fmt, nullptr);
  if (!m.stream) throw std::runtime_error("movie: cannot add a stream");
  m.stream->time_base = m.enc->time_base;
  check(avcodec_parameters_from_context(m.stream->codecpar, m.enc), "stream parameters");
  if (!options.title.empty()) av_dict_set(&m.fmt->metadata, "title", options.title.c_str(), 0);
  if (!options.comment.empty())
    av_dict_set(&m.fmt->metadata, "comment", options.comment.c_str(), 0);

  check(avio_open(&m.fmt->pb, m.tmp.c_str(), AVIO_FLAG_WRITE), "opening " + m.tmp);
  m.open_file = true;
  AVDictionary* mux = nullptr;
  av_dict_set(&mux, "movflags", "+faststart", 0);  // the index first: plays while loading
  const int r = avformat_write_header(m.fmt, &mux);
  av_dict_free(&mux);
  check(r, "writing the header of " + m.tmp);

  m.sws = sws_getContext(m.enc_width, m.enc_height, AV_PIX_FMT_RGBA, m.enc_width, m.enc_height,
                         AV_PIX_FMT_YUV420P, SWS_BICUBIC | SWS_ACCURATE_RND | SWS_BITEXACT, nullptr,
                         nullptr, nullptr);
  if (!m.sws) throw std::runtime_error("movie: no RGBA to yuv420p conversion");
  m.yuv = av_frame_alloc();
  m.pkt = av_packet_alloc();
  if (!m.yuv || !m.pkt) throw std::runtime_error("movie: out of memory");
  m.yuv->format = AV_PIX_FMT_YUV420P;
  m.yuv->width = m.enc_width;
  m.yuv->height = m.enc_height;
  check(av_frame_get_buffer(m.yuv, 0), "frame buffer");
  // Slack after the last row: the converter's vector loads may read a little
  // past it, and what they read must not be whatever the heap held.
  m.padded.assign(std::size_t(m.enc_width) * std::size_t(m.enc_height) * 4 + 256, 255);
}

MovieWriter::~MovieWriter() = default;

int MovieWriter::frames() const {
  return static_cast<int>(impl_->next_pts);
}

void MovieWriter::add(const Image& frame) {
  Impl& m = *impl_;
  if (m.finished) throw std::logic_error("movie: add() after finish()");
  if (frame.width != m.width || frame.height != m.height)
    throw std::invalid_argument("movie: frame " + std::to_string(frame.width) + "x" +
                                std::to_string(frame.height) + " in a " + std::to_string(m.width) +
                                "x" + std::to_string(m.height) + " movie");
  const std::size_t row = std::size_t(m.width) * 4, enc_row = std::size_t(m.enc_width) * 4;
  for (int y = 0; y < m.height; ++y)
    std::copy_n(frame.rgba.data() + std::size_t(y) * row, row,
                m.padded.data() + std::size_t(y) * enc_row);
  check(av_frame_make_writable(m.yuv), "frame buffer");
  // The planes whole, line padding included (a new buffer from
  // make_writable is uninitialised), so that nothing the encoder could read
  // depends on the heap.
  for (int p = 0; p < 3; ++p) {
    const int rows = p == 0 ? m.enc_height : (m.enc_height + 1) / 2;
    std::memset(m.yuv->data[p], 0, std::size_t(m.yuv->linesize[p]) * std::size_t(rows));
  }
  const std::uint8_t* src[1] = {m.padded.data()};
  const int src_stride[1] = {static_cast<int>(enc_row)};
  sws_scale(m.sws, src, src_stride, 0, m.enc_height, m.yuv->data, m.yuv->linesize);
  m.yuv->pts = m.next_pts++;
  check(avcodec_send_frame(m.enc, m.yuv), "encoding frame " + std::to_string(m.yuv->pts));
  m.drain(false);
}

void MovieWriter::finish() {
  Impl& m = *impl_;
  if (m.finished) return;
  check(avcodec_send_frame(m.enc, nullptr), "flushing the encoder");
  m.drain(true);
  check(av_write_trailer(m.fmt), "writing the trailer of " + m.tmp);
  check(avio_closep(&m.fmt->pb), "closing " + m.tmp);
  m.open_file = false;
  std::filesystem::rename(m.tmp, m.path);
  m.finished = true;
}

}  // namespace granudrag::render
